// The OpenCASCADE part of the B-spline module: include/qmp/bspline/step_export.h says what and why.
#include <qmp/bspline/step_export.h>

#include <qmp/bspline/internal/parallel.h>

#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRep_Builder.hxx>
#include <Geom_BSplineSurface.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESControl_Writer.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_Printer.hxx>
#include <Precision.hxx>
#include <STEPControl_Writer.hxx>
#include <Standard_Failure.hxx>
#include <StepBasic_Product.hxx>
#include <StepData_Protocol.hxx>
#include <StepData_StepModel.hxx>
#include <StepData_StepWriter.hxx>
#include <StepData_WriterLib.hxx>
#include <StepRepr_RepresentationItem.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <TCollection_HAsciiString.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Face.hxx>
#include <TransferBRep.hxx>
#include <TransferBRep_ShapeMapper.hxx>
#include <Transfer_FinderProcess.hxx>
#include <XSControl_TransferWriter.hxx>
#include <XSControl_WorkSession.hxx>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <streambuf>
#include <string>

namespace qmp {
namespace bspline {
namespace {

// The uniform unclamped surface as OpenCASCADE holds it (non-periodic, all knots simple), then
// restricted to [0, m] x [0, n], which clamps it.
Handle(Geom_BSplineSurface) to_occt(const Uniform_bicubic_surface& s) {
  const int m = s.spans_u(), n = s.spans_v();
  TColgp_Array2OfPnt poles(1, m + 3, 1, n + 3);
  for (int b = 0; b <= n + 2; ++b)
    for (int a = 0; a <= m + 2; ++a) {
      const Point_3& p = s.control_point(a, b);
      poles.SetValue(a + 1, b + 1, gp_Pnt(p.x(), p.y(), p.z()));
    }
  auto knots = [](const std::vector<double>& k, TColStd_Array1OfReal& values, TColStd_Array1OfInteger& mults) {
    for (std::size_t i = 0; i < k.size(); ++i) {
      values.SetValue(static_cast<int>(i) + 1, k[i]);
      mults.SetValue(static_cast<int>(i) + 1, 1);
    }
  };
  TColStd_Array1OfReal uk(1, m + 7), vk(1, n + 7);
  TColStd_Array1OfInteger um(1, m + 7), vm(1, n + 7);
  knots(s.knots_u(), uk, um);
  knots(s.knots_v(), vk, vm);
  Handle(Geom_BSplineSurface) surface =
      new Geom_BSplineSurface(poles, uk, vk, um, vm, Uniform_bicubic_surface::degree, Uniform_bicubic_surface::degree);
  surface->Segment(0, m, 0, n);
  return surface;
}

TopoDS_Compound to_compound(const std::vector<Patch_surface>& surfaces, std::vector<TopoDS_Face>* faces = nullptr) {
  BRep_Builder builder;
  TopoDS_Compound compound;
  builder.MakeCompound(compound);
  for (const Patch_surface& ps : surfaces) {
    BRepBuilderAPI_MakeFace face(to_occt(ps.surface), Precision::Confusion());
    if (!face.IsDone()) {
      std::ostringstream out;
      out << "OpenCASCADE cannot make a face of the surface of patch " << ps.patch;
      throw std::runtime_error(out.str());
    }
    builder.Add(compound, face.Face());
    if (faces) faces->push_back(face.Face());
  }
  return compound;
}

// OpenCASCADE's translators print statistics to standard output through the default messenger;
// a library must not write to the caller's terminal. Raise the printers' level to failures only
// for the duration of a call, and restore it.
class Quiet_messenger {
 public:
  Quiet_messenger() {
    for (Message_SequenceOfPrinters::Iterator it(Message::DefaultMessenger()->Printers()); it.More(); it.Next()) {
      saved_.emplace_back(it.Value(), it.Value()->GetTraceLevel());
      it.Value()->SetTraceLevel(Message_Fail);
    }
  }
  ~Quiet_messenger() {
    for (auto& p : saved_) p.first->SetTraceLevel(p.second);
  }
  Quiet_messenger(const Quiet_messenger&) = delete;
  Quiet_messenger& operator=(const Quiet_messenger&) = delete;

 private:
  std::vector<std::pair<Handle(Message_Printer), Message_Gravity>> saved_;
};

template <typename F>
void occt_call(const std::string& what, F f) {
  const Quiet_messenger quiet;
  try {
    f();
  } catch (const Standard_Failure& e) {
    throw std::runtime_error(what + ": OpenCASCADE: " + e.GetMessageString());
  }
}

// A file written through a large buffer that flushes (`std::endl`, `std::flush`) do not empty:
// OpenCASCADE's IGES writer ends each of its 80-column lines with `std::endl`, which on a
// `std::ofstream` is one system call per line (most of the IGES time at 1M quads).
class Unflushed_file : public std::streambuf {
 public:
  explicit Unflushed_file(const std::string& file) : out_(file, std::ios::binary | std::ios::trunc), buffer_(1 << 20) {
    setp(buffer_.data(), buffer_.data() + buffer_.size());
  }
  bool is_open() const { return out_.is_open(); }
  /// Writes what is buffered and closes the file; false if anything failed since it was opened.
  bool close() {
    const bool drained = drain();
    out_.close();
    return drained && !out_.fail();
  }

 protected:
  int_type overflow(int_type c) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return out_ ? 0 : -1; }

 private:
  bool drain() {
    out_.write(pbase(), pptr() - pbase());
    setp(buffer_.data(), buffer_.data() + buffer_.size());
    return static_cast<bool>(out_);
  }
  std::ofstream out_;
  std::vector<char> buffer_;
};

// Opens `file`, lets `print` write to it and closes it.
template <typename Print>
void write_file(const std::string& file, Print print) {
  Unflushed_file buffer(file);
  if (!buffer.is_open()) throw std::runtime_error("cannot write " + file);
  std::ostream out(&buffer);
  const bool printed = out && print(out);
  if (!buffer.close() || !printed) throw std::runtime_error("cannot write " + file);
}

// Writes the translated model as `STEPControl_Writer::Write` does, without the work session's
// `SendAll`: that first builds the graph of the model's entities and a copy map of all of them,
// for file splitting and modifiers that this export does not use.
//
// The data section is formatted in parallel, by blocks of consecutive entities, each block into
// a string of its own (which also frees the writer's lines, one OpenCASCADE string each, as it
// goes), a few blocks per thread at a time, written in order before the next ones are formatted
// (so that the text is not all held at once). An entity's text depends only on the entity and on
// the numbers of the entities it refers to (the model's, fixed): `StepData_StepWriter::SendEntity`
// starts each entity on a new line with a cleared line state, so a writer of its own per block
// gives the lines that `StepData_StepWriter::SendModel` gives. Around the entities, `SendModel`
// writes the header section and, if the model had failed checks when it was read, comments (a
// translated model was not read).
void write_STEP_model(const std::string& file, STEPControl_Writer& writer) {
  const Handle(StepData_Protocol) protocol = Handle(StepData_Protocol)::DownCast(writer.WS()->Protocol());
  if (protocol.IsNull()) throw std::runtime_error("cannot write " + file + ": OpenCASCADE has no STEP protocol");
  const Handle(StepData_StepModel) model = writer.Model();
  StepData_StepWriter header(model);
  header.SendModel(protocol, true);        // the header section only
  const StepData_WriterLib lib(protocol);  // made here: its constructor updates a static cache
  constexpr int block = 1 << 14;           // entities per block
  constexpr std::size_t blocks_at_once = 16;
  const int entities = model->NbEntities();
  const std::size_t blocks = (entities + block - 1) / block;
  write_file(file, [&](std::ostream& out) {
    out << "ISO-10303-21;\n";
    const bool printed = header.Print(out);
    out << "DATA;\n";
    std::vector<std::string> texts(blocks_at_once);
    for (std::size_t start = 0; start < blocks; start += blocks_at_once) {
      const std::size_t end = std::min(blocks, start + blocks_at_once);
      internal::parallel_for(tbb::blocked_range<std::size_t>(start, end, 1),
                             [&](const tbb::blocked_range<std::size_t>& range) {
                               for (std::size_t b = range.begin(); b != range.end(); ++b) {
                                 StepData_StepWriter data(model);
                                 const int first = static_cast<int>(b) * block + 1;
                                 for (int i = first; i < first + block && i <= entities; ++i) data.SendEntity(i, lib);
                                 std::ostringstream text;
                                 data.Print(text);
                                 texts[b - start] = text.str();
                               }
                             });
      for (std::size_t b = start; b < end; ++b)
        out.write(texts[b - start].data(), static_cast<std::streamsize>(texts[b - start].size()));
    }
    out << "ENDSEC;\nEND-ISO-10303-21;\n";
    return printed && out.good();
  });
}

// The model's name: `name`, else the stem of `file`, else a generic one (a STEP product needs one).
std::string model_name(const std::string& file, const std::string& name) {
  if (!name.empty()) return name;
  const std::size_t slash = file.find_last_of("/\\");
  std::string stem = slash == std::string::npos ? file : file.substr(slash + 1);
  const std::size_t dot = stem.find_last_of('.');
  if (dot != std::string::npos && dot > 0) stem.resize(dot);
  return stem.empty() ? "qmp model" : stem;
}

// Writes `shape` as AP214 in millimetres, its product named `name` and face `faces[i]` named
// "<name> patch <patches[i]>" (the name of the STEP advanced face that the face became).
void write_named_STEP(const std::string& file, const TopoDS_Shape& shape, const std::vector<TopoDS_Face>& faces,
                      const std::vector<long long>& patches, const std::string& name) {
  STEPControl_Writer writer;
  Interface_Static::SetCVal("write.step.schema", "AP214IS");
  Interface_Static::SetCVal("write.step.unit", "MM");
  // Without the entity graph (compgraph false): only the work session's own selections use it.
  if (writer.Transfer(shape, STEPControl_AsIs, false) != IFSelect_RetDone)
    throw std::runtime_error("cannot write " + file + ": OpenCASCADE cannot translate the model to STEP");
  const Handle(Transfer_FinderProcess) finder = writer.WS()->TransferWriter()->FinderProcess();
  for (std::size_t i = 0; i < faces.size(); ++i) {
    Handle(Standard_Transient) item;
    if (!finder->FindTypedTransient(TransferBRep::ShapeMapper(finder, faces[i]),
                                    STANDARD_TYPE(StepRepr_RepresentationItem), item))
      continue;
    const std::string face_name = name + " patch " + std::to_string(patches[i]);
    Handle(StepRepr_RepresentationItem)::DownCast(item)->SetName(new TCollection_HAsciiString(face_name.c_str()));
  }
  // The product: named and identified by the model's name (the translator's default is its own
  // name, and `write.step.product.name` gets a number appended).
  const Handle(StepData_StepModel) step = writer.Model();
  for (int i = 1; i <= step->NbEntities(); ++i) {
    const Handle(StepBasic_Product) product = Handle(StepBasic_Product)::DownCast(step->Value(i));
    if (product.IsNull()) continue;
    product->SetId(new TCollection_HAsciiString(name.c_str()));
    product->SetName(new TCollection_HAsciiString(name.c_str()));
  }
  write_STEP_model(file, writer);
}

}  // namespace

void write_STEP(const std::string& file, const std::vector<Patch_surface>& surfaces, const std::string& name) {
  occt_call("cannot write " + file, [&] {
    std::vector<TopoDS_Face> faces;
    const TopoDS_Compound compound = to_compound(surfaces, &faces);
    std::vector<long long> patches;
    for (const Patch_surface& ps : surfaces) patches.push_back(static_cast<long long>(ps.patch));
    write_named_STEP(file, compound, faces, patches, model_name(file, name));
  });
}

void write_IGES(const std::string& file, const std::vector<Patch_surface>& surfaces) {
  occt_call("cannot write " + file, [&] {
    IGESControl_Controller::Init();
    IGESControl_Writer writer("MM", 0);  // mode 0: faces as trimmed surfaces, read by most CAD tools
    if (!writer.AddShape(to_compound(surfaces)))
      throw std::runtime_error("cannot write " + file + ": OpenCASCADE cannot translate the surfaces to IGES");
    writer.ComputeModel();
    write_file(file, [&](std::ostream& out) { return writer.Write(out); });
  });
}

}  // namespace bspline
}  // namespace qmp

// --- The watertight model as one B-rep ------------------------------------------------------------

#include <BRepCheck_Analyzer.hxx>
#include <BRepLib.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <Geom2d_Line.hxx>
#include <Geom_BSplineCurve.hxx>
#include <ShapeAnalysis_FreeBounds.hxx>
#include <TColgp_Array1OfPnt.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shell.hxx>
#include <TopoDS_Solid.hxx>
#include <TopoDS_Vertex.hxx>
#include <TopoDS_Wire.hxx>

#include <algorithm>
#include <map>
#include <numeric>

namespace qmp {
namespace bspline {
namespace {

// Distinct knots and multiplicities of a full knot vector.
void split_knots(const std::vector<double>& full, Handle(TColStd_HArray1OfReal) & values,
                 Handle(TColStd_HArray1OfInteger) & mults) {
  std::vector<double> v;
  std::vector<int> m;
  for (double k : full) {
    if (!v.empty() && k == v.back()) {
      ++m.back();
    } else {
      v.push_back(k);
      m.push_back(1);
    }
  }
  values = new TColStd_HArray1OfReal(1, static_cast<int>(v.size()));
  mults = new TColStd_HArray1OfInteger(1, static_cast<int>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) {
    values->SetValue(static_cast<int>(i) + 1, v[i]);
    mults->SetValue(static_cast<int>(i) + 1, m[i]);
  }
}

gp_Pnt to_pnt(const Point_3& p) { return gp_Pnt(p.x(), p.y(), p.z()); }

Handle(Geom_BSplineCurve) to_occt(const Bspline_curve& c) {
  TColgp_Array1OfPnt poles(1, static_cast<int>(c.poles().size()));
  for (std::size_t i = 0; i < c.poles().size(); ++i) poles.SetValue(static_cast<int>(i) + 1, to_pnt(c.poles()[i]));
  Handle(TColStd_HArray1OfReal) k;
  Handle(TColStd_HArray1OfInteger) m;
  split_knots(c.knots(), k, m);
  return new Geom_BSplineCurve(poles, k->Array1(), m->Array1(), 3);
}

Handle(Geom_BSplineSurface) to_occt(const Bspline_surface& s) {
  TColgp_Array2OfPnt poles(1, s.poles_u(), 1, s.poles_v());
  for (int b = 0; b < s.poles_v(); ++b)
    for (int a = 0; a < s.poles_u(); ++a) poles.SetValue(a + 1, b + 1, to_pnt(s.pole(a, b)));
  Handle(TColStd_HArray1OfReal) ku, kv;
  Handle(TColStd_HArray1OfInteger) mu, mv;
  split_knots(s.knots_u(), ku, mu);
  split_knots(s.knots_v(), kv, mv);
  return new Geom_BSplineSurface(poles, ku->Array1(), kv->Array1(), mu->Array1(), mv->Array1(), 3, 3);
}

std::size_t count_free_edges(const TopoDS_Shape& shape) {
  ShapeAnalysis_FreeBounds free(shape, Standard_False, Standard_True);  // no splitting into wires of closed/open
  std::size_t count = 0;
  for (const TopoDS_Compound& c : {free.GetClosedWires(), free.GetOpenWires()}) {
    TopTools_IndexedMapOfShape map;
    TopExp::MapShapes(c, TopAbs_EDGE, map);
    count += map.Extent();
  }
  return count;
}

struct Built_brep {
  TopoDS_Shape shape;
  Brep_summary summary;
  std::vector<TopoDS_Face> faces;  ///< by patch index
  std::vector<long long> patches;  ///< the patch ids
};

Built_brep to_brep(const Watertight_model& model) {
  if (model.patches.empty()) throw std::runtime_error("the model has no patch");
  BRep_Builder builder;
  Bnd_Box box;
  for (const Model_chain& c : model.chains)
    for (const Point_3& p : c.curve.poles()) box.Add(to_pnt(p));
  const double size = box.IsVoid() ? 0.0 : std::sqrt(box.SquareExtent());
  const double tolerance = std::max(Precision::Confusion(), 1e-10 * size);

  std::map<long long, std::size_t> index_of;
  for (std::size_t p = 0; p < model.patches.size(); ++p) index_of[model.patches[p].patch] = p;

  std::map<std::size_t, TopoDS_Vertex> vertex_of;
  auto vertex = [&](std::size_t v, const Point_3& p) {
    auto it = vertex_of.find(v);
    if (it != vertex_of.end()) return it->second;
    TopoDS_Vertex tv;
    builder.MakeVertex(tv, to_pnt(p), tolerance);
    return vertex_of[v] = tv;
  };
  std::vector<TopoDS_Edge> edges(model.chains.size());
  for (std::size_t c = 0; c < model.chains.size(); ++c) {
    const Model_chain& mc = model.chains[c];
    if (mc.curve.poles().empty()) throw std::runtime_error("the model has a chain without curve");
    builder.MakeEdge(edges[c], to_occt(mc.curve), tolerance);
    builder.Add(edges[c], vertex(mc.vertices.front(), mc.curve.poles().front()).Oriented(TopAbs_FORWARD));
    builder.Add(edges[c], vertex(mc.vertices.back(), mc.curve.poles().back()).Oriented(TopAbs_REVERSED));
  }
  std::vector<TopoDS_Face> faces(model.patches.size());
  for (std::size_t p = 0; p < model.patches.size(); ++p) {
    const Model_patch& mp = model.patches[p];
    const double m = mp.surface.spans_u(), n = mp.surface.spans_v();
    builder.MakeFace(faces[p], to_occt(mp.surface), tolerance);
    TopoDS_Wire wire;
    builder.MakeWire(wire);
    // Counter-clockwise in (u, v): bottom and right along their direction, top and left against it.
    for (int side = 0; side < 4; ++side) {
      std::vector<Model_side_piece> pieces = mp.sides[side];
      if (side >= 2) std::reverse(pieces.begin(), pieces.end());
      for (const Model_side_piece& piece : pieces) {
        const double edges_in_chain = static_cast<double>(model.chains[piece.chain].vertices.size() - 1);
        // Chain parameter t -> side parameter first + t (forward) or first + edges - t.
        const double start = piece.reversed ? piece.first + edges_in_chain : piece.first;
        const double step = piece.reversed ? -1.0 : 1.0;
        gp_Pnt2d origin;
        gp_Dir2d direction(1, 0);
        switch (side) {
          case 0:
            origin = gp_Pnt2d(start, 0);
            direction = gp_Dir2d(step, 0);
            break;
          case 1:
            origin = gp_Pnt2d(m, start);
            direction = gp_Dir2d(0, step);
            break;
          case 2:
            origin = gp_Pnt2d(start, n);
            direction = gp_Dir2d(step, 0);
            break;
          default:
            origin = gp_Pnt2d(0, start);
            direction = gp_Dir2d(0, step);
            break;
        }
        builder.UpdateEdge(edges[piece.chain], new Geom2d_Line(origin, direction), faces[p], tolerance);
        const bool along_side = !piece.reversed;
        const bool loop_along_side = side < 2;
        builder.Add(wire,
                    edges[piece.chain].Oriented(along_side == loop_along_side ? TopAbs_FORWARD : TopAbs_REVERSED));
      }
    }
    wire.Closed(true);
    builder.Add(faces[p], wire);
  }
  for (std::size_t c = 0; c < model.chains.size(); ++c) {
    builder.Range(edges[c], 0, static_cast<double>(model.chains[c].vertices.size() - 1));
    builder.SameRange(edges[c], true);
    builder.SameParameter(edges[c], true);
  }

  // Connected components of patches across inner chains.
  std::vector<std::size_t> parent(model.patches.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::size_t border_chains = 0;
  std::vector<char> open(model.patches.size(), 0);
  for (const Model_chain& c : model.chains) {
    if (c.on_border()) {
      ++border_chains;
      open[index_of.at(c.left_patch >= 0 ? c.left_patch : c.right_patch)] = 1;
      continue;
    }
    parent[find(index_of.at(c.left_patch))] = find(index_of.at(c.right_patch));
  }
  std::map<std::size_t, std::vector<std::size_t>> components;
  for (std::size_t p = 0; p < model.patches.size(); ++p) components[find(p)].push_back(p);

  Built_brep result;
  result.faces = faces;
  for (const Model_patch& mp : model.patches) result.patches.push_back(mp.patch);
  TopoDS_Compound compound;
  builder.MakeCompound(compound);
  std::vector<TopoDS_Shape> parts;
  for (const auto& entry : components) {
    TopoDS_Shell shell;
    builder.MakeShell(shell);
    bool closed = true;
    for (std::size_t p : entry.second) {
      builder.Add(shell, faces[p]);
      if (open[p]) closed = false;
    }
    shell.Closed(closed && BRep_Tool::IsClosed(shell));
    ++result.summary.shells;
    if (shell.Closed()) {
      TopoDS_Solid solid;
      builder.MakeSolid(solid);
      builder.Add(solid, shell);
      BRepLib::OrientClosedSolid(solid);
      ++result.summary.solids;
      parts.push_back(solid);
    } else {
      parts.push_back(shell);
    }
  }
  if (parts.size() == 1) {
    result.shape = parts[0];
  } else {
    for (const TopoDS_Shape& s : parts) builder.Add(compound, s);
    result.shape = compound;
  }
  TopTools_IndexedMapOfShape map;
  TopExp::MapShapes(result.shape, TopAbs_FACE, map);
  result.summary.faces = map.Extent();
  map.Clear();
  TopExp::MapShapes(result.shape, TopAbs_EDGE, map);
  result.summary.edges = map.Extent();
  map.Clear();
  TopExp::MapShapes(result.shape, TopAbs_VERTEX, map);
  result.summary.vertices = map.Extent();
  result.summary.border_chains = border_chains;
  result.summary.valid = BRepCheck_Analyzer(result.shape).IsValid();
  result.summary.free_edges = count_free_edges(result.shape);
  if (!result.summary.valid)
    throw std::runtime_error("OpenCASCADE finds the B-rep of the model invalid (BRepCheck_Analyzer)");
  return result;
}

}  // namespace

Brep_summary write_STEP(const std::string& file, const Watertight_model& model, const std::string& name) {
  Brep_summary summary;
  occt_call("cannot write " + file, [&] {
    const Built_brep b = to_brep(model);
    summary = b.summary;
    write_named_STEP(file, b.shape, b.faces, b.patches, model_name(file, name));
  });
  return summary;
}

Brep_summary write_IGES(const std::string& file, const Watertight_model& model) {
  Brep_summary summary;
  occt_call("cannot write " + file, [&] {
    const Built_brep b = to_brep(model);
    summary = b.summary;
    IGESControl_Controller::Init();
    IGESControl_Writer writer("MM", 1);  // mode 1: B-rep entities, the topology kept
    if (!writer.AddShape(b.shape))
      throw std::runtime_error("cannot write " + file + ": OpenCASCADE cannot translate the model to IGES");
    writer.ComputeModel();
    write_file(file, [&](std::ostream& out) { return writer.Write(out); });
  });
  return summary;
}

}  // namespace bspline
}  // namespace qmp

// --- The joins of a STEP file, read back -----------------------------------------------------------

#include <Geom2d_Curve.hxx>
#include <GeomLProp_SLProps.hxx>
#include <STEPControl_Reader.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopTools_ListOfShape.hxx>

#include <cmath>

namespace qmp {
namespace bspline {
namespace {

constexpr double degrees_per_radian = 57.295779513082320876798;

// The angles between the normals of `f0` and `f1` (as oriented in their shell) at `samples` points
// of their common edge `e`, ends included; a point where a normal is undefined is left out.
std::vector<double> join_angles(const TopoDS_Edge& e, const TopoDS_Face& f0, const TopoDS_Face& f1, int samples) {
  std::vector<double> out;
  double first = 0, last = 0;
  const Handle(Geom2d_Curve) c0 = BRep_Tool::CurveOnSurface(e, f0, first, last);
  double first1 = 0, last1 = 0;
  const Handle(Geom2d_Curve) c1 = BRep_Tool::CurveOnSurface(e, f1, first1, last1);
  if (c0.IsNull() || c1.IsNull()) return out;
  const Handle(Geom_Surface) s0 = BRep_Tool::Surface(f0), s1 = BRep_Tool::Surface(f1);
  for (int k = 0; k < samples; ++k) {
    const double w = samples > 1 ? static_cast<double>(k) / (samples - 1) : 0.5;
    const gp_Pnt2d p0 = c0->Value(first + w * (last - first)), p1 = c1->Value(first1 + w * (last1 - first1));
    GeomLProp_SLProps l0(s0, p0.X(), p0.Y(), 1, Precision::Confusion());
    GeomLProp_SLProps l1(s1, p1.X(), p1.Y(), 1, Precision::Confusion());
    if (!l0.IsNormalDefined() || !l1.IsNormalDefined()) continue;
    gp_Dir n0 = l0.Normal(), n1 = l1.Normal();
    if (f0.Orientation() == TopAbs_REVERSED) n0.Reverse();
    if (f1.Orientation() == TopAbs_REVERSED) n1.Reverse();
    out.push_back(n0.Angle(n1) * degrees_per_radian);
  }
  return out;
}

// The largest normal jump across the multiple-knot lines of a B-spline face, sampled as
// `measure_face_creases()` does (8 times per unit of the other parameter, ends included), with the
// one-sided derivatives of the spans on both sides (`LocalD1`).
void face_creases(const Handle(Geom_BSplineSurface) & s, Step_joins_report& r) {
  for (const bool along_u : {true, false}) {
    const int knots = along_u ? s->NbUKnots() : s->NbVKnots();
    const int other = along_u ? s->NbVKnots() : s->NbUKnots();
    auto other_knot = [&](int j) { return along_u ? s->VKnot(j) : s->UKnot(j); };
    for (int i = 2; i < knots; ++i) {
      if ((along_u ? s->UMultiplicity(i) : s->VMultiplicity(i)) < 2) continue;
      const double t = along_u ? s->UKnot(i) : s->VKnot(i);
      double worst = 0;
      const int samples = static_cast<int>(std::lround(8 * (other_knot(other) - other_knot(1))));
      for (int k = 0; k <= samples; ++k) {
        const double x = other_knot(1) + static_cast<double>(k) / 8;
        int j = 1;  // the span [knot j, knot j + 1) holding x, the last one at the end
        while (j + 1 < other && other_knot(j + 1) <= x) ++j;
        gp_Pnt p;
        gp_Vec du[2], dv[2];
        for (int side = 0; side < 2; ++side) {
          if (along_u)
            s->LocalD1(t, x, i - 1 + side, i + side, j, j + 1, p, du[side], dv[side]);
          else
            s->LocalD1(x, t, j, j + 1, i - 1 + side, i + side, p, du[side], dv[side]);
        }
        const gp_Vec n0 = du[0].Crossed(dv[0]), n1 = du[1].Crossed(dv[1]);
        if (n0.Magnitude() > 0 && n1.Magnitude() > 0) worst = std::max(worst, n0.Angle(n1) * degrees_per_radian);
      }
      ++r.crease_lines;
      r.crease_lines_over_one_degree += worst > 1;
      r.max_crease = std::max(r.max_crease, worst);
    }
  }
}

// The value below which a share `q` of `v` lies (v is reordered).
double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return 0;
  const auto at = v.begin() + static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), at, v.end());
  return *at;
}

}  // namespace

Step_joins_report measure_STEP_joins(const std::string& file, int samples_per_edge, double feature_median_degrees) {
  Step_joins_report r;
  occt_call("cannot read " + file, [&] {
    STEPControl_Reader reader;
    if (reader.ReadFile(file.c_str()) != IFSelect_RetDone) throw std::runtime_error("cannot read " + file);
    reader.TransferRoots();
    const TopoDS_Shape shape = reader.OneShape();
    TopTools_IndexedDataMapOfShapeListOfShape edge_faces;
    TopExp::MapShapesAndAncestors(shape, TopAbs_EDGE, TopAbs_FACE, edge_faces);
    std::vector<double> smooth;
    for (int i = 1; i <= edge_faces.Extent(); ++i) {
      std::vector<TopoDS_Face> faces;
      for (TopTools_ListOfShape::Iterator it(edge_faces(i)); it.More(); it.Next())
        if (std::none_of(faces.begin(), faces.end(), [&](const TopoDS_Face& f) { return f.IsSame(it.Value()); }))
          faces.push_back(TopoDS::Face(it.Value()));
      if (faces.size() != 2) continue;
      ++r.shared_edges;
      std::vector<double> a = join_angles(TopoDS::Edge(edge_faces.FindKey(i)), faces[0], faces[1], samples_per_edge);
      if (a.empty()) continue;
      std::vector<double> sorted = a;
      if (quantile(sorted, 0.5) > feature_median_degrees) {
        ++r.feature_joins;
        continue;
      }
      ++r.smooth_joins;
      const double worst = *std::max_element(a.begin(), a.end());
      r.smooth_joins_over_one_degree += worst > 1;
      r.smooth_joins_over_twenty_degrees += worst > 20;
      smooth.insert(smooth.end(), a.begin(), a.end());
    }
    r.samples = smooth.size();
    if (!smooth.empty()) {
      r.max = *std::max_element(smooth.begin(), smooth.end());
      double sum = 0;
      std::size_t under = 0;
      for (double a : smooth) {
        sum += a;
        under += a < 0.1;
      }
      r.mean = sum / static_cast<double>(smooth.size());
      r.share_under_tenth_degree = static_cast<double>(under) / static_cast<double>(smooth.size());
      r.p90 = quantile(smooth, 0.9);
      r.p99 = quantile(smooth, 0.99);
    }
    for (TopExp_Explorer x(shape, TopAbs_FACE); x.More(); x.Next()) {
      ++r.faces;
      const Handle(Geom_BSplineSurface) s =
          Handle(Geom_BSplineSurface)::DownCast(BRep_Tool::Surface(TopoDS::Face(x.Current())));
      if (!s.IsNull()) face_creases(s, r);
    }
  });
  return r;
}

}  // namespace bspline
}  // namespace qmp
