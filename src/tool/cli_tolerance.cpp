// `--tolerance` of `qmp partition` and `qmp fit`: the paper's layout reduced by the deviation of its
// fitted surfaces (qmp::bspline::reduce_to_tolerance(), "Layouts by tolerance" in doc/bspline.md).
#include "cli_tolerance.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace qmp_cli {

nlohmann::ordered_json tolerance_json(const Tolerance_outcome& outcome) {
  const qmp::bspline::Tolerance_layout& t = outcome.layout;
  return {{"tolerance", t.tolerance},
          {"tolerance_relative", t.bbox_diagonal > 0 ? t.tolerance / t.bbox_diagonal : 0.0},
          {"patches_before", t.patches_before},
          {"patches", t.patches},
          {"removed", t.removed},
          {"tried", t.tried},
          {"refused_by_structure", t.removal.rejected_structure},
          {"refused_by_deviation", t.refused_deviation},
          {"refused_frozen", t.refused_frozen},
          {"worse_joins", t.worse_joins},
          {"patches_fitted", t.patches_fitted},
          {"rounds", t.rounds},
          {"frozen_faces", t.frozen_faces},
          {"max_deviation", t.deviation.max},
          {"max_deviation_relative", t.deviation.max_relative},
          {"within_tolerance", t.within_tolerance}};
}

std::string tolerance_summary(const Tolerance_outcome& outcome) {
  const qmp::bspline::Tolerance_layout& t = outcome.layout;
  std::ostringstream out;
  out << "tolerance " << t.tolerance << " (" << t.tolerance / t.bbox_diagonal
      << " of the diagonal): " << t.patches_before << " -> " << t.patches << " patches, max deviation "
      << t.deviation.max << " (" << t.deviation.max_relative << "), " << t.rounds
      << (t.rounds == 1 ? " round" : " rounds") << "\n";
  return out.str();
}

std::shared_ptr<Tolerance_outcome> reduce_to_tolerance(const std::string& input, const Mesh& mesh,
                                                       qmp::Motorcycle_graph<Mesh>& mg,
                                                       const Partition_options& options, qmp::Method method) {
  auto outcome = std::make_shared<Tolerance_outcome>();
  with_named_parameters(options, method, [&](const auto& np) {
    namespace bp = qmp::bspline::parameters;
    const auto fit = [&](const auto& tolerance) {
      return bp::samples_per_quad(
          options.fit_samples_per_quad.value_or(qmp::bspline::defaults::samples_per_quad),
          bp::feature_angle(options.fit_feature_angle.value_or(qmp::bspline::defaults::feature_angle),
                            bp::exact_deviation(options.fit_exact_deviation, tolerance)));
    };
    outcome->layout =
        options.tolerance->absolute
            ? qmp::bspline::reduce_to_tolerance(mesh, mg, fit(bp::absolute_tolerance(options.tolerance->value, np)))
            : qmp::bspline::reduce_to_tolerance(mesh, mg, fit(bp::tolerance(options.tolerance->value, np)));
  });
  const qmp::bspline::Tolerance_layout& t = outcome->layout;
  auto round_up = [](double x) {  // to 3 significant digits, so that the value suggested is enough
    const double unit = std::pow(10.0, std::floor(std::log10(x)) - 2);
    return std::ceil(x / unit) * unit;
  };
  if (!t.within_tolerance) {
    const qmp::bspline::Patch_deviation& worst =
        *std::max_element(t.deviation.patches.begin(), t.deviation.patches.end(),
                          [](const auto& a, const auto& b) { return a.max < b.max; });
    std::ostringstream message;
    message << input << ": the paper's layout itself deviates by " << t.deviation.max_relative
            << " of the bounding-box diagonal (" << t.deviation.max << ", at patch " << worst.patch
            << "), beyond the tolerance " << t.tolerance / t.bbox_diagonal << " (" << t.tolerance
            << "): removing paths cannot bring it within; give --tolerance " << round_up(t.deviation.max_relative)
            << " or more";
    throw std::runtime_error(message.str());
  }
  return outcome;
}

}  // namespace qmp_cli
