// Finite-time disturbance observer (FTDO), eq. (7): Levant's second-order robust exact
// differentiator run on each measured velocity (xdot, ydot, thetadot) with the nominal model's
// known acceleration f + g u fed forward:
//
//   Y0' = G0 + f + g u,   G0 = -xi1 Lq^(1/3) |Y0 - v|^(2/3) sign(Y0 - v) + Y1
//   Y1' = G1,             G1 = -xi2 Lq^(1/2) |Y1 - G0|^(1/2) sign(Y1 - G0) + Y2
//   Y2' = -xi3 Lq sign(Y2 - G1)
//
// Y1 estimates the lumped disturbance d (everything the nominal model does not explain:
// external disturbance, mass/inertia error, saturation is excluded because the applied
// torques are fed forward), Y2 estimates d'. Lq must bound |d''|.
//
// Discretisation at the control period tau (optionally split into `substeps`, holding v and u):
//   euler:        Y_i += tau Y_i'                          (d-hat error O(Lq tau^2))
//   homogeneous:  as euler, plus the Taylor term Y0 += tau^2/2 Y2 of Livne and Levant
//                 (Automatica 2014), which keeps the discrete differentiator's accuracy
//                 homogeneous in tau.
// Initialised with Y0 = measured velocity, Y1 = Y2 = 0 (docs/paper-notes.md section 2).
#pragma once

#include "model.h"
#include "types.h"

namespace wmr {

enum class FtdoDiscretization { kEuler, kHomogeneous };
// The torque fed forward as g u: the saturated command (default; what a real controller knows)
// or, an oracle for ablation, the torque at the wheels after actuation delay, lag and rate
// limit. Under a delay D the commanded input makes the observer learn g (u(t - D) - u(t)) as
// disturbance; the applied input removes that term and leaves the law's own delay sensitivity.
enum class FtdoInput { kCommanded, kApplied };

struct FtdoParams {
  // Levant (2003) gains {1.1, 1.5, 2} for the second-order differentiator.
  double xi1 = 2.0;
  double xi2 = 1.5;
  double xi3 = 1.1;
  // Lq [m/s^4 or rad/s^4]: bound on |d''|. The paper's (48) has |d_y''| <= 17.8 m/s^4;
  // 30 leaves margin for the lumped model error under 30 % mass and inertia uncertainty.
  double lq = 30.0;
  FtdoDiscretization discretization = FtdoDiscretization::kEuler;
  int substeps = 1;
  FtdoInput input = FtdoInput::kCommanded;

  template <class A>
  void Serialize(A& a) {
    static const Names<FtdoDiscretization> kinds = {{"euler", FtdoDiscretization::kEuler},
                                                    {"homogeneous", FtdoDiscretization::kHomogeneous}};
    static const Names<FtdoInput> inputs = {{"commanded", FtdoInput::kCommanded}, {"applied", FtdoInput::kApplied}};
    a.Num(WMR_NVP(xi1), Positive());
    a.Num(WMR_NVP(xi2), Positive());
    a.Num(WMR_NVP(xi3), Positive());
    a.Num(WMR_NVP(lq), Positive(), "m/s^4 or rad/s^4", "bound on |d''|");
    a.Enum(WMR_NVP(discretization), kinds);
    a.Int(WMR_NVP(substeps), 1, 1000);
    a.Enum(WMR_NVP(input), inputs, "torque fed forward: commanded, or applied (after actuation; an oracle)");
  }
};

class Ftdo {
 public:
  explicit Ftdo(const FtdoParams& p);
  void Reset(const State& s);
  // Advances the observer over one control period tau with measured state s and the torques
  // actually applied (after saturation), expressed as u1, u2.
  void Update(const RobotParams& nominal, const State& s, const Inputs& applied, double tau);
  Vec3 Estimate() const { return y1_; }      // d-hat (Y1)
  Vec3 RateEstimate() const { return y2_; }  // d-hat' (Y2)
  Vec3 VelocityEstimate() const { return y0_; }

 private:
  FtdoParams p_;
  double l13_, l12_;  // Lq^(1/3), Lq^(1/2): fixed, so computed once
  Vec3 y0_{0, 0, 0}, y1_{0, 0, 0}, y2_{0, 0, 0};
};

}  // namespace wmr
