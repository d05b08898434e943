#include "zmpc/model/kkt.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace zmpc {
namespace {

// Both axes at once: lane 0 the x axis, lane 1 the y axis. Every lane computes the scalar
// expression of one axis, term for term, so that the figures are bit for bit those of the
// per-axis code (no reassociation).
using Pair = Eigen::Array2d;

// Entries r and r + 3 of a stacked 6-vector: one row of the state (or of lambda), both axes.
inline Pair rows(const double* v, int r) { return Pair(v[r], v[r + 3]); }
inline Pair pair(const double* v) { return Pair(v[0], v[1]); }
inline double max_of(const Pair& v) { return std::max(v(0), v(1)); }
// max(max(acc, v_x), v_y): the per-axis fold, in the same order (NaN is dropped the same way).
inline double fold_max(double acc, const Pair& v) { return std::max(std::max(acc, v(0)), v(1)); }

// The objective's weights of eq. (2.1) halved, two to a pair: (jerk, zmp), (velocity, acc.).
struct HalfWeights {
  Pair jerk_zmp, velocity_acceleration;
  explicit HalfWeights(const Weights& w)
      : jerk_zmp(0.5 * w.jerk, 0.5 * w.zmp),
        velocity_acceleration(0.5 * w.velocity, 0.5 * w.acceleration) {}
};
// f + the terms of sample k of eq. (2.1), added one by one: (w_jerk/2) |u|^2, (w_zmp/2) |e|^2
// (e = z - zref - shift), then those of the velocity and acceleration; each |v|^2 = v_x v_x
// + v_y v_y. The four squared norms are summed two at a time (the lanes: the same bits).
inline double objective_terms(double f, const HalfWeights& c, const Pair& u, const Pair& e,
                              const double* x) {
  const Pair ue_x(u(0), e(0)), ue_y(u(1), e(1));
  const Pair va_x = Eigen::Map<const Pair>(x + 1), va_y = Eigen::Map<const Pair>(x + 4);
  const Pair a = c.jerk_zmp * (ue_x * ue_x + ue_y * ue_y);
  const Pair b = c.velocity_acceleration * (va_x * va_x + va_y * va_y);
  return f + a(0) + a(1) + b(0) + b(1);
}
// max(a, max(b, c)) per lane, as std::max (Eigen's max keeps its NaN behaviour).
inline Pair max3(const Pair& a, const Pair& b, const Pair& c) { return a.max(b.max(c)); }

// Equal bits: a value computed from them again would be the same bits.
inline bool same_bits(double a, double b) {
  std::uint64_t x, y;
  std::memcpy(&x, &a, sizeof x);
  std::memcpy(&y, &b, sizeof y);
  return x == y;
}
// v[0] or v[1] is not +-0 (NaN included): what `v[a] != 0.0` tests, both at once.
inline bool any_nonzero(const double* v) {
  std::uint64_t x, y;
  std::memcpy(&x, v, sizeof x);
  std::memcpy(&y, v + 1, sizeof y);
  return ((x | y) << 1) != 0;
}

// One interval's coefficients of eq. (1.3), each in both lanes.
struct PairDynamics {
  Pair T = Pair::Zero(), a13 = Pair::Zero(), b1 = Pair::Zero(), b2 = Pair::Zero();
  PairDynamics() = default;
  explicit PairDynamics(const SampleDynamics& d)
      : T(Pair::Constant(d.T)), a13(Pair::Constant(d.a13)), b1(Pair::Constant(d.b1)),
        b2(Pair::Constant(d.b2)) {}
};

// p.dynamics(k) for k = 0, 1, 2, ... in order, made again only when (T, h, h_next) differ
// from the previous interval's: walks hold them over runs of samples (the same bits either
// way). Called for k = 1, 2, ... in order. Two slots: at(k - 1) stays valid while at(k) is
// in use.
class DynamicsRun {
 public:
  explicit DynamicsRun(const Problem& p)
      : p_(p), h_held_(same_bits(p.preview[0].h, p.initial.h)) {
    slot_[0] = PairDynamics(p.dynamics(0));
  }
  DynamicsRun(const DynamicsRun&) = delete;  // current_ points into slot_
  const PairDynamics& first() const { return slot_[0]; }
  const PairDynamics& at(int k) {
    const PreviewSample& q = p_.preview[static_cast<std::size_t>(k)];
    const PreviewSample& prev = p_.preview[static_cast<std::size_t>(k - 1)];
    // (T_k, h_{k-1}, h_k) against (T_{k-1}, h_{k-2}, h_{k-1}): h_held_ is h_{k-1} = h_{k-2}.
    const bool h_held = same_bits(q.h, prev.h);
    if (!(same_bits(q.T, prev.T) & h_held & h_held_)) {
      current_ = current_ == slot_ ? slot_ + 1 : slot_;
      *current_ = PairDynamics(SampleDynamics::make(q.T, prev.h, q.h));
    }
    h_held_ = h_held;
    return *current_;
  }

 private:
  const Problem& p_;
  bool h_held_;
  PairDynamics slot_[2];
  PairDynamics* current_ = slot_;
};

// R(theta_k) in both lanes, cos and sin computed again only when theta changes (walks hold
// it over a step). With v' = (v_y, v_x): R v = c v + (-s, s) v', R^T v = c v + (s, -s) v'.
class Rotation {
 public:
  explicit Rotation(double theta) { compute(theta); }
  void set(double theta) {
    if (!same_bits(theta, theta_)) compute(theta);
  }
  Pair apply(const Pair& v) const { return cs_ * v + sn_apply_ * v.reverse(); }
  Pair apply_transposed(const Pair& v) const { return cs_ * v + sn_transposed_ * v.reverse(); }

 private:
  void compute(double theta) {
    const double cs = std::cos(theta), sn = std::sin(theta);
    theta_ = theta;
    cs_ = Pair::Constant(cs), sn_apply_ = Pair(-sn, sn), sn_transposed_ = Pair(sn, -sn);
  }
  double theta_ = 0.0;
  Pair cs_, sn_apply_, sn_transposed_;
};

// Per footstep variable i, for one call: R(theta_i) and Delta r_i = R(theta_i) s_i (as
// FootstepVariable::world_shift, term for term), and the sums of its stationarity, eq. (7.3).
// Left uninitialised by default (arrays of them cost nothing without footsteps).
struct FootstepRows {
  double cs, sn;
  Pair world;   // Delta r_i
  Pair sum;     // sum_k a_ki R_i^T (R_k mu_k - w_zmp e_k)
  double terms; // max_k a_ki max(|w_zmp e_k|, |mu_k|): its scale
  FootstepRows() = default;
  FootstepRows(const FootstepVariable& f, const double* s)
      : cs(std::cos(f.theta)), sn(std::sin(f.theta)),
        world(cs * s[0] - sn * s[1], sn * s[0] + cs * s[1]), sum(Pair::Zero()), terms(0.0) {}
  // R_i^T v = (c v_x + s v_y, -s v_x + c v_y).
  Pair apply_transposed(const Pair& v) const {
    return Pair(cs * v(0) + sn * v(1), -sn * v(0) + cs * v(1));
  }
};

// Problem::support_shift(k, s) from the footsteps' Delta r_i, the same operations in the
// same order (the same bits): shift_k = sum of a_ki Delta r_i over the shares of sample k.
inline Pair support_shift(const PreviewSample& q, const FootstepRows* feet) {
  Pair d = Pair::Zero();
  for (const FootstepShare& f : q.footsteps)
    if (f.index >= 0) d += f.share * feet[f.index].world;
  return d;
}
inline void footstep_rows(const Problem& p, const Solution& s, FootstepRows* feet) {
  for (int i = 0; i < p.footstep_count(); ++i)
    feet[i] =
        FootstepRows(p.footsteps[static_cast<std::size_t>(i)], s.footstep_shift.col(i).data());
}

// The scales of sample k's residuals: the magnitudes of the summed terms, |A| |x| + |B| |u|,
// |A|^T |lambda| etc. (componentwise backward error), so that a product that cancels does not
// shrink its own yardstick; each over both axes, as the 6-vector norms of eq. (2.4)-(2.5).
// They are needed rarely: their inputs are read again rather than kept live.
double dynamics_scale(const double* xp, const double* x, const double* u, const PairDynamics& in) {
  const Pair m0 = rows(xp, 0).abs(), m1 = rows(xp, 1).abs(), m2 = rows(xp, 2).abs();
  const Pair au = pair(u).abs();
  const Pair e0 = m0 + in.T * m1 + in.a13.abs() * m2 + in.b1.abs() * au;
  const Pair e1 = m1 + in.T * m2 + in.b2 * au, e2 = m2 + in.T * au;
  const Pair scale = max3(e0, e1, e2).max(max3(rows(x, 0).abs(), rows(x, 1).abs(), rows(x, 2).abs()));
  return fold_max(1.0, scale);
}
double state_stationarity_scale(const Weights& w, const double* x, const Pair& ref,
                                const double* l, const double* ln, const double* mu,
                                const PairDynamics& next) {
  const Pair n0 = rows(ln, 0).abs(), n1 = rows(ln, 1).abs(), n2 = rows(ln, 2).abs();
  Pair scale = max3(n0, next.T * n0 + n1, next.a13.abs() * n0 + next.T * n1 + n2);
  scale = scale.max(pair(mu).abs());
  // w_zmp z_k and w_zmp zref_k apart (the terms summed): far from the origin their rounding,
  // not their difference, sets what the residual can reach.
  scale = scale.max((w.zmp * rows(x, 0)).abs()).max((w.zmp * ref).abs()).max(rows(l, 0).abs());
  scale = scale.max((w.velocity * rows(x, 1)).abs()).max(rows(l, 1).abs());
  scale = scale.max((w.acceleration * rows(x, 2)).abs()).max(rows(l, 2).abs());
  return fold_max(1.0, scale);
}
double input_stationarity_scale(const Weights& w, const double* u, const double* l,
                                const PairDynamics& in) {
  const Pair coupling =
      in.b1.abs() * rows(l, 0).abs() + in.b2 * rows(l, 1).abs() + in.T * rows(l, 2).abs();
  return fold_max(1.0, (w.jerk * pair(u)).abs().max(coupling));
}

// The figures of samples 1..N (N >= 1) into r, every residual summed into probe. Scalar code
// per axis, both axes in the two lanes of a Pair (this runs inside every solve as the solvers'
// self-check). Scales are >= 1, so they are computed only where the ratio could be a new
// maximum. Maxima and sums are kept lane-wise and folded once after the loop (the same
// figures: maxima are exact); a NaN the maxima drop is in the probe too, which then
// overrides every figure.
// Without footstep variables (kShifts false) the shift is left out instead of added as 0.0:
// only the sign of a zero in the reference can differ, which no figure shows. With them, the
// footsteps' stationarity sums of eq. (7.3) are accumulated in the same pass (into feet).
// With kObjective, the samples' terms of the objective too, as sample_objective sums them.
template <bool kShifts, bool kObjective = false>
void sample_residuals(const Problem& p, const Solution& s, const Weights& w, KktResiduals& r,
                      double& probe, FootstepRows* feet, double* objective = nullptr) {
  const int n = p.size();
  static constexpr double kZero6[6] = {};  // lambda_{N+1} = 0, eq. (2.5)
  static const PairDynamics kNone;         // A_N = 0: no coupling after the last sample
  const Pair w_zmp = Pair::Constant(w.zmp), w_velocity = Pair::Constant(w.velocity);
  const Pair w_acceleration = Pair::Constant(w.acceleration), w_jerk = Pair::Constant(w.jerk);
  const Vector6 x0 = p.initial.stacked();
  DynamicsRun dynamics(p);
  const PairDynamics* in = &dynamics.first();  // from sample k-1 to k
  // Lane-wise, folded once after the loop: the maxima of |d|, of |st| and |su|, of the bound
  // violations, and the probe's sums.
  Pair dynamics_abs = Pair::Zero(), stationarity_abs = Pair::Zero();
  Pair bound_violation = Pair::Zero(), sums = Pair::Zero();
  double stationarity_rel = 0.0;
  const Pair ones = Pair::Ones();
  // The relative figures so far in both lanes, to rule samples out (see below).
  Pair dynamics_gate = Pair::Zero(), stationarity_gate = Pair::Zero();
  // Rarely updated, kept in r (fewer spills in the loop: 0.9% of its instructions).
  r.dynamics_relative = 0.0, r.complementarity = 0.0, r.complementarity_relative = 0.0;
  const HalfWeights c(p.weights);
  double f_sum = 0.0;  // the objective's terms
  Rotation rot(p.preview[0].theta);
  for (int k = 1; k <= n; ++k) {
    const PreviewSample& q = p.preview[static_cast<std::size_t>(k - 1)];
    const double* xp = k == 1 ? x0.data() : s.state.col(k - 2).data();  // x_{k-1}
    const double* x = s.state.col(k - 1).data();
    const double* l = s.dynamics_multiplier.col(k - 1).data();  // lambda_k
    const double* uc = s.jerk.col(k - 1).data();
    const double* muc = s.bound_multiplier.col(k - 1).data();
    const bool last = k == n;
    const PairDynamics& next = last ? kNone : dynamics.at(k);
    const double* ln = last ? kZero6 : s.dynamics_multiplier.col(k).data();  // lambda_{k+1}
    const Pair u = pair(uc);
    Pair shift = Pair::Zero();
    if (kShifts) shift = support_shift(q, feet);
    rot.set(q.theta);
    const Pair ref = kShifts ? Pair(pair(q.zmp_ref.data()) + shift) : pair(q.zmp_ref.data());
    const Pair x0k = rows(x, 0), x1k = rows(x, 1), x2k = rows(x, 2);
    if (kObjective) {  // the operations of sample_objective
      Pair e = x0k - pair(q.zmp_ref.data());
      if (kShifts) e -= shift;
      f_sum = objective_terms(f_sum, c, u, e, x);
    }

    // Dynamics, eq. (2.4): A_{k-1} x_{k-1} + B_{k-1} u_{k-1} - x_k.
    const Pair xp0 = rows(xp, 0), xp1 = rows(xp, 1), xp2 = rows(xp, 2);
    const Pair d0 = xp0 + in->T * xp1 + in->a13 * xp2 + in->b1 * u - x0k;
    const Pair d1 = xp1 + in->T * xp2 + in->b2 * u - x1k;
    const Pair d2 = xp2 + in->T * u - x2k;
    sums += d0, sums += d1, sums += d2;
    const Pair dm = max3(d0.abs(), d1.abs(), d2.abs());
    // Stationarity in x_k, eq. (2.5): Q x + q - lambda_k + A_k^T lambda_{k+1} - Rbar_k mu_k.
    const Pair l0 = rows(l, 0), l1 = rows(l, 1), l2 = rows(l, 2);
    const Pair n0 = rows(ln, 0), n1 = rows(ln, 1), n2 = rows(ln, 2);
    // R mu = 0 at the many samples with mu = 0 (+-0): no term then (the sign of a zero of st0
    // shows in no figure).
    const bool bound = any_nonzero(muc);
    const Pair wz = w_zmp * x0k;
    Pair st0 = wz - w_zmp * ref - l0 + n0;
    if (bound) st0 -= rot.apply(pair(muc));
    const Pair st1 = w_velocity * x1k - l1 + (next.T * n0 + n1);
    const Pair st2 = w_acceleration * x2k - l2 + (next.a13 * n0 + next.T * n1 + n2);
    sums += st0, sums += st1, sums += st2;
    const Pair sm = max3(st0.abs(), st1.abs(), st2.abs());
    // Stationarity in u_{k-1}: w_jerk u + B_{k-1}^T lambda_k.
    const Pair su = w_jerk * u + in->b1 * l0 + in->b2 * l1 + in->T * l2;
    sums += su;
    const Pair um = su.abs();
    dynamics_abs = dynamics_abs.max(dm), stationarity_abs = stationarity_abs.max(sm.max(um));
    // The relative figures: the scale of (2.5) is at least max(1, |lambda_k|, |w_zmp z_k|),
    // that of (2.4) and of the input's at least 1, and a rounded quotient does not grow with
    // its divisor: a sample whose lanes are within the figures so far, each with the bound of
    // its own lane, is ruled out (most are). The others are measured as one per-axis fold.
    const Pair floor = max3(l0.abs(), l1.abs(), l2.abs()).max(wz.abs()).max(ones);
    const Pair excess = (dm - dynamics_gate).max(um.max(sm / floor) - stationarity_gate);
    if (max_of(excess) > 0.0) {
      const double dyn = max_of(dm), st_norm = max_of(sm), su_norm = max_of(um);
      double& dynamics_rel = r.dynamics_relative;
      if (!(dyn <= dynamics_rel))
        dynamics_rel = std::max(dynamics_rel, dyn / dynamics_scale(xp, x, uc, *in));
      if (!(st_norm / fold_max(1.0, floor) <= stationarity_rel))
        stationarity_rel = std::max(
            stationarity_rel, st_norm / state_stationarity_scale(w, x, ref, l, ln, muc, next));
      if (!(su_norm <= stationarity_rel))
        stationarity_rel =
            std::max(stationarity_rel, su_norm / input_stationarity_scale(w, uc, l, *in));
      dynamics_gate = Pair::Constant(dynamics_rel);
      stationarity_gate = Pair::Constant(stationarity_rel);
    }

    // Eq. (7.3), the terms of sample k for each footstep i it names: a_ki R_i^T (R_k mu_k -
    // w_zmp e_k), e_k = z_k - zref_k - shift_k, in the order of the per-footstep loop.
    if (kShifts) {
      const Pair mu = pair(muc);
      const Pair e = w_zmp * (x0k - pair(q.zmp_ref.data()) - shift);
      const Pair t = rot.apply(mu) - e;
      // The terms' magnitude: w_zmp e_k and, as in the scale of (2.5), w_zmp z_k and the
      // moved reference apart (e_k is their rounded difference).
      const double e_max = max_of(e.abs().max((w_zmp * x0k).abs()).max((w_zmp * ref).abs()));
      const double mu_max = max_of(mu.abs());
      for (const FootstepShare& f : q.footsteps) {
        if (f.index < 0) continue;
        FootstepRows& g = feet[f.index];
        g.sum += f.share * g.apply_transposed(t);
        g.terms = std::max(std::max(g.terms, f.share * e_max), f.share * mu_max);
      }
    }

    // Bounds on R^T z and complementarity with mu (positive: lower, negative: upper).
    const Pair local = rot.apply_transposed(kShifts ? Pair(x0k - shift) : x0k);  // R^T (z - shift)
    sums += local;
    const Pair lo = pair(q.zmp_min.data()), hi = pair(q.zmp_max.data());
    bound_violation = bound_violation.max((lo - local).max(local - hi));
    if (bound) {
      for (int a = 0; a < 2; ++a) {
        if (muc[a] != 0.0) {
          const double v = local(a);
          const double gap = muc[a] > 0.0 ? std::abs(v - lo(a)) : std::abs(hi(a) - v);
          const double m = std::abs(muc[a]);
          r.complementarity = std::max(r.complementarity, m * gap);
          r.complementarity_relative =
              std::max(r.complementarity_relative, m * gap / std::max(1.0, m));
        }
      }
    }
    in = &next;
  }
  r.dynamics = fold_max(0.0, dynamics_abs), r.stationarity = fold_max(0.0, stationarity_abs);
  r.stationarity_relative = stationarity_rel;
  r.bound_violation = fold_max(0.0, bound_violation);
  probe = probe + sums(0) + sums(1);
  if (kObjective) *objective = f_sum;
}

// The figures of a problem with footstep variables: those of its samples (with shifts) and
// those of its footsteps' stationarity and bounds.
void footstep_residuals(const Problem& p, const Solution& s, const Weights& w,
                        KktResiduals& r, double& probe, double* objective) {
  // footsteps <= kMaxFootstepVariables here: the solution's shift columns are bounded by it.
  FootstepRows feet[kMaxFootstepVariables];
  footstep_rows(p, s, feet);
  if (objective) {
    *objective = 0.0;
    if (p.size() > 0) sample_residuals<true, true>(p, s, w, r, probe, feet, objective);
    for (int i = 0; i < p.footstep_count(); ++i)  // as objective() adds them
      *objective += 0.5 * p.footsteps[static_cast<std::size_t>(i)].weight *
                    s.footstep_shift.col(i).squaredNorm();
  } else if (p.size() > 0) {
    sample_residuals<true>(p, s, w, r, probe, feet);
  }
  // Stationarity in s_i, eq. (7.3): mu_i s_i + sum_k a_ki R_i^T (R_k mu_k - w_zmp e_k) - nu_i,
  // the sums accumulated by sample_residuals in its one pass over the samples (O(N + m), no
  // allocation: solvers call this inside solve()).
  for (int i = 0; i < p.footstep_count(); ++i) {
    const FootstepVariable& f = p.footsteps[static_cast<std::size_t>(i)];
    const Vector2 sum(feet[i].sum(0), feet[i].sum(1));
    const double terms = feet[i].terms;
    const Vector2 si = s.footstep_shift.col(i), nu = s.footstep_multiplier.col(i);
    const Vector2 g = f.weight * si + sum - nu;
    probe += g.sum() + si.sum();
    const double scale = std::max({1.0, f.weight * si.cwiseAbs().maxCoeff(), terms,
                                   nu.cwiseAbs().maxCoeff()});
    r.stationarity = std::max(r.stationarity, g.lpNorm<Eigen::Infinity>());
    r.stationarity_relative = std::max(r.stationarity_relative, g.lpNorm<Eigen::Infinity>() / scale);
    for (int a = 0; a < 2; ++a) {
      const double lo = f.shift_min(a), hi = f.shift_max(a), v = si(a);
      r.bound_violation = std::max({r.bound_violation, lo - v, v - hi});
      const double gap = nu(a) > 0.0 ? std::abs(v - lo) : nu(a) < 0.0 ? std::abs(hi - v) : 0.0;
      const double mabs = std::abs(nu(a));
      if (mabs > 0.0) {
        r.complementarity = std::max(r.complementarity, mabs * gap);
        r.complementarity_relative =
            std::max(r.complementarity_relative, mabs * gap / std::max(1.0, mabs));
      }
    }
  }
}

// The samples' terms of the objective, eq. (2.1), with the references moved by the shifts
// (eq. 7.1) when kShifts; both axes of each term in a Pair, summed x then y (the operations
// of per-axis squared norms).
template <bool kShifts>
double sample_objective(const Problem& p, const Solution& s, const FootstepRows* feet) {
  const HalfWeights c(p.weights);
  double f = 0.0;
  for (int k = 1; k <= p.size(); ++k) {
    const PreviewSample& q = p.preview[static_cast<std::size_t>(k - 1)];
    const double* x = s.state.col(k - 1).data();
    Pair e = rows(x, 0) - pair(q.zmp_ref.data());
    if (kShifts) e -= support_shift(q, feet);
    f = objective_terms(f, c, pair(s.jerk.col(k - 1).data()), e, x);
  }
  return f;
}

// Every share of a sample names no footstep (index < 0) or one of the problem's m > 0
// variables: the sums of eq. (7.1)-(7.3) read only those (check_problem reports the rest).
bool shares_in_range(const Problem& p) {
  const int m = p.footstep_count();
  for (const PreviewSample& q : p.preview)
    for (const FootstepShare& f : q.footsteps)
      if (f.index >= m) return false;
  return true;
}

// compute_kkt_residuals, and with `f` the objective as objective() computes it.
KktResiduals residuals(const Problem& p, const Solution& s, const Weights& w, double* f) {
  KktResiduals r;
  const int n = p.size();
  const int footsteps = p.footstep_count();
  if (s.size() != n || s.jerk.cols() != n || s.dynamics_multiplier.cols() != n ||
      s.bound_multiplier.cols() != n || s.footstep_shift.cols() != footsteps ||
      s.footstep_multiplier.cols() != footsteps || (footsteps > 0 && !shares_in_range(p))) {
    r.stationarity = r.dynamics = r.bound_violation = r.complementarity = INFINITY;
    r.stationarity_relative = r.dynamics_relative = r.complementarity_relative = INFINITY;
    if (f) *f = std::nan("");  // as objective(): the solution does not belong to the problem
                               // (or the problem names footsteps it does not have)
    return r;
  }
  // std::max drops NaN: every residual is also summed into `probe`, so that a NaN or an
  // infinity anywhere in the solution poisons the result.
  double probe = 0.0;
  if (footsteps > 0) footstep_residuals(p, s, w, r, probe, f);
  if (footsteps == 0) {
    if (f) *f = 0.0;
    if (n > 0 && f) sample_residuals<false, true>(p, s, w, r, probe, nullptr, f);
    if (n > 0 && !f) sample_residuals<false>(p, s, w, r, probe, nullptr);
  }
  // NaN anywhere must not read as a small residual.
  if (!std::isfinite(probe)) {
    r.stationarity = r.dynamics = r.bound_violation = r.complementarity = INFINITY;
    r.stationarity_relative = r.dynamics_relative = r.complementarity_relative = INFINITY;
  }
  auto poison = [](double& v) { if (std::isnan(v)) v = INFINITY; };
  poison(r.stationarity), poison(r.dynamics), poison(r.bound_violation);
  poison(r.complementarity), poison(r.stationarity_relative), poison(r.dynamics_relative);
  poison(r.complementarity_relative);
  return r;
}

}  // namespace

double KktResiduals::max_relative() const {
  return std::max({stationarity_relative, dynamics_relative, bound_violation,
                   complementarity_relative});
}

KktResiduals compute_kkt_residuals(const Problem& p, const Solution& s) {
  return compute_kkt_residuals(p, s, p.weights);
}

KktResiduals compute_kkt_residuals(const Problem& p, const Solution& s, const Weights& w) {
  return residuals(p, s, w, nullptr);
}

KktResiduals compute_kkt_residuals(const Problem& p, const Solution& s, const Weights& w,
                                   double& f) {
  return residuals(p, s, w, &f);
}

double objective(const Problem& p, const Solution& s) {
  if (s.size() != p.size() || s.jerk.cols() != p.size() ||
      s.footstep_count() != p.footstep_count() ||
      (p.footstep_count() > 0 && !shares_in_range(p)))
    return std::nan("");  // the solution does not belong to this problem, or a bad index
  if (p.footstep_count() == 0) return sample_objective<false>(p, s, nullptr);
  FootstepRows feet[kMaxFootstepVariables];  // Delta r_i once, not per sample
  footstep_rows(p, s, feet);
  double f = sample_objective<true>(p, s, feet);
  for (int i = 0; i < p.footstep_count(); ++i)
    f += 0.5 * p.footsteps[static_cast<std::size_t>(i)].weight *
         s.footstep_shift.col(i).squaredNorm();
  return f;
}

}  // namespace zmpc
