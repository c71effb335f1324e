// area_preserving2d: area-preserving curve shortening, X_t = (kappa - <kappa>) n, with
// <kappa> = (1/L) \oint kappa ds (paper Sec. 7.2, eq. (92)), for closed curves (for an
// x-periodic graph <kappa> = 0 and this is curvature2d).
//
//   runner --model area_preserving2d                                     # fig07, the default
//   runner --model area_preserving2d --config share/configs/table_x2_kmk.toml
//   runner --model area_preserving2d --set model.formulation=cartesian-rk4 --set time.scheme=rk4
//          --set time.dt=2e-4                                             # the explicit reference
//
// The enclosed area changes at the rate A_t = -\oint U ds = -L (<kappa> - <kappa>) = 0.
// The kernel's strand::plane::FlowModel supplies both formulations (kappa-L with the paper's
// eqs. (30)-(32), or the points evolved directly), the reconstruction and the diagnostics; this
// model states only U and its leading order: U differs from kappa by a constant, so dU/dkappa = 1
// and the stiff symbol is -(2 pi k / L)^2 as for curvature2d.
#include "strand/geometry/plane_flow.hpp"
#include "strand/plugin/plugin.hpp"

namespace strand::area_preserving2d {

class AreaPreservingFlow final : public plane::FlowModel {
 public:
  Field normal_velocity(const plane::FlowInput& in) const override {
    return in.kappa() - in.arclength_mean(in.kappa());
  }
  plane::LeadingOrder leading_order(const plane::FlowInput& in) const override {
    return {2, Field::Ones(in.kappa().size())};
  }
};

}  // namespace strand::area_preserving2d

STRAND_REGISTER_MODEL(strand::area_preserving2d::AreaPreservingFlow,
                      "area-preserving curve shortening X_t = (kappa - <kappa>) n (kappa-L, paper Sec. 7.2)",
                      strand_area_preserving2d_default_toml)
