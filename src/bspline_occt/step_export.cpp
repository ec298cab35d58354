// The OpenCASCADE part of the B-spline module: include/qmp/bspline/step_export.h says what and why.
#include <qmp/bspline/step_export.h>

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
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <TopoDS_Compound.hxx>

#include <sstream>
#include <stdexcept>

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

TopoDS_Compound to_compound(const std::vector<Patch_surface>& surfaces) {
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

}  // namespace

void write_STEP(const std::string& file, const std::vector<Patch_surface>& surfaces) {
  occt_call("cannot write " + file, [&] {
    STEPControl_Writer writer;
    Interface_Static::SetCVal("write.step.schema", "AP214IS");
    Interface_Static::SetCVal("write.step.unit", "MM");
    if (writer.Transfer(to_compound(surfaces), STEPControl_AsIs) != IFSelect_RetDone)
      throw std::runtime_error("cannot write " + file + ": OpenCASCADE cannot translate the surfaces to STEP");
    if (writer.Write(file.c_str()) != IFSelect_RetDone) throw std::runtime_error("cannot write " + file);
  });
}

void write_IGES(const std::string& file, const std::vector<Patch_surface>& surfaces) {
  occt_call("cannot write " + file, [&] {
    IGESControl_Controller::Init();
    IGESControl_Writer writer("MM", 0);  // mode 0: faces as trimmed surfaces, read by most CAD tools
    if (!writer.AddShape(to_compound(surfaces)))
      throw std::runtime_error("cannot write " + file + ": OpenCASCADE cannot translate the surfaces to IGES");
    writer.ComputeModel();
    if (!writer.Write(file.c_str())) throw std::runtime_error("cannot write " + file);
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

Brep_summary write_STEP(const std::string& file, const Watertight_model& model) {
  Brep_summary summary;
  occt_call("cannot write " + file, [&] {
    const Built_brep b = to_brep(model);
    summary = b.summary;
    STEPControl_Writer writer;
    Interface_Static::SetCVal("write.step.schema", "AP214IS");
    Interface_Static::SetCVal("write.step.unit", "MM");
    if (writer.Transfer(b.shape, STEPControl_AsIs) != IFSelect_RetDone)
      throw std::runtime_error("cannot write " + file + ": OpenCASCADE cannot translate the model to STEP");
    if (writer.Write(file.c_str()) != IFSelect_RetDone) throw std::runtime_error("cannot write " + file);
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
    if (!writer.Write(file.c_str())) throw std::runtime_error("cannot write " + file);
  });
  return summary;
}

}  // namespace bspline
}  // namespace qmp
