"""Pages of the offline viewer inside a notebook."""

import html


def notebook_frame(page, height=600):
    """``page`` (a whole HTML document) in an iframe, as a notebook shows it: the page keeps its own
    scripts and styles, apart from the notebook's."""
    return (
        f'<iframe srcdoc="{html.escape(page, quote=True)}" '
        f'style="width: 100%; height: {int(height)}px; border: 0" sandbox="allow-scripts"></iframe>'
    )
