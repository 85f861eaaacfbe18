#include "models/sensitivity/band_offset_derivative.h"

#include <array>
#include <stdexcept>

#include "models/loads/parameter_dual.h"

namespace shotdyn {

BandOffsetDerivative::BandOffsetDerivative(BandContact band, std::optional<RiflingCoupling> rifling, int component,
                                           double step)
    : band_(std::move(band)), rifling_(std::move(rifling)), component_(component), step_(step) {
  if (component_ != 0 && component_ != 1) throw std::logic_error("BandOffsetDerivative: component is 0 (y) or 1 (z)");
  if (rifling_ && (rifling_->Nodes()[0] != band_.Nodes()[0] || rifling_->Nodes()[1] != band_.Nodes()[1]))
    throw std::logic_error("BandOffsetDerivative: the rifling does not act at the band's point");
}

std::string BandOffsetDerivative::Name() const {
  return "d(band '" + band_.Params().name + "')/d(offset[" + std::to_string(component_) + "])";
}

void BandOffsetDerivative::Evaluate(double t, std::span<const NodeKinematics<double>> x,
                                    std::span<NodeWrench<double>> out) const {
  // The state as constants; the one direction is the offset's component (y_L or z_L).
  const std::array<NodeKinematics<ParameterDual>, 2> xd = ConstantKinematics<2>(x);
  const Vec3<double>& o = band_.Params().point.offset_L;
  Vec3<ParameterDual> offset_L;
  for (int k = 0; k < 3; ++k) offset_L(k) = ParameterVariable(o(k), k == 1 + component_ ? 1.0 : 0.0);
  std::array<NodeWrench<ParameterDual>, 2> w;
  band_.ComputeAt<ParameterDual>(t, xd, offset_L, w);
  if (rifling_) {
    std::array<NodeWrench<ParameterDual>, 2> wr;
    rifling_->ComputeAt<ParameterDual>(t, xd, offset_L, wr);
    for (size_t n = 0; n < 2; ++n) {
      w[n].f_G += wr[n].f_G;
      w[n].m_L += wr[n].m_L;
    }
  }
  ScaledDerivative<2>(w, step_, out);
}

}  // namespace shotdyn
