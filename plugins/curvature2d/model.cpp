// curvature2d: plane curve shortening, X_t = kappa n (paper Sec. 2.1, eqs. (9)-(11) for a
// general period P), for closed curves and for curves periodic with a shift.
//
//   runner --model curvature2d                                    # fig01, the default
//   runner --model curvature2d --config share/configs/fig06.toml  # the star
//
// The kernel's kappa-L frame (strand/geometry/frame2d.hpp) supplies the kinematics, the tangential
// velocity, the reconstruction and the diagnostics; this model states only U = kappa.
#include "strand/geometry/plane_flow.hpp"
#include "strand/plugin/plugin.hpp"

namespace {

class CurvatureFlow final : public strand::plane::FlowModel {
 public:
  strand::Field normal_velocity(const strand::plane::FlowInput& in) const override { return in.kappa(); }
  // U = kappa: dU/dkappa = 1, the paper's symbol -(2 pi k / L)^2.
  strand::plane::LeadingOrder leading_order(const strand::plane::FlowInput& in) const override {
    return {2, strand::Field::Ones(in.kappa().size())};
  }
};

}  // namespace

STRAND_REGISTER_MODEL(CurvatureFlow, "plane curve shortening X_t = kappa n (kappa-L, paper Sec. 2.1, 7.1)",
                      strand_curvature2d_default_toml)
