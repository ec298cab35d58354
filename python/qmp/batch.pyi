import os
from typing import Any, Dict, List, Optional, Sequence, Union

MESH_EXTENSIONS: tuple

def mesh_files(suite: Union[str, os.PathLike, Sequence[Union[str, os.PathLike]]]) -> List[str]: ...
def run_mesh(path: Union[str, os.PathLike], methods: Sequence[str] = ..., fit: bool = False, fit_samples: int = 8, **parameters: Any) -> List[Dict[str, Any]]: ...
def run(
    files: Union[str, os.PathLike, Sequence[Union[str, os.PathLike]]],
    methods: Sequence[str] = ...,
    fit: bool = False,
    client: Any = None,
    frame: Optional[bool] = None,
    fit_samples: int = 8,
    **parameters: Any,
) -> Any: ...
