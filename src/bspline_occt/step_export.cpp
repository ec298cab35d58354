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
