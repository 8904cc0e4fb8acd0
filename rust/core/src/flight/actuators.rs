//! The second-order actuators of docs/physics.md section 4, one per joint.

use crate::error::{check_finite, check_len, CoreError, CoreResult};

/// The second-order actuators of docs/physics.md section 4, one per joint:
/// `qddot = -2 zeta w qdot - w^2 (q - q_c)`, with no acceleration beyond the
/// rate limit or outward at an angle limit.
#[derive(Debug, Clone)]
pub struct Actuators {
    damping: Vec<f64>,
    stiffness: Vec<f64>,
    q_min: Vec<f64>,
    q_max: Vec<f64>,
    rate_max: Vec<f64>,
}

impl Actuators {
    /// Natural frequencies `omega` (rad/s, > 0), damping ratios `zeta`
    /// (>= 0), angle limits (`q_min < q_max`, infinite for none) and rate
    /// limits (> 0, infinite for none), one per joint.
    pub fn new(
        omega: &[f64],
        zeta: &[f64],
        q_min: &[f64],
        q_max: &[f64],
        rate_max: &[f64],
    ) -> CoreResult<Self> {
        let nj = omega.len();
        for (name, v) in [
            ("zeta", zeta),
            ("q_min", q_min),
            ("q_max", q_max),
            ("rate_max", rate_max),
        ] {
            check_len(name, v, nj, 1)?;
        }
        for j in 0..nj {
            let bad = |name: &'static str, value: f64, rule: &'static str| {
                Err(CoreError::InvalidArgument { name, value, rule })
            };
            if !(omega[j].is_finite() && omega[j] > 0.0) {
                return bad(
                    "actuator omega",
                    omega[j],
                    "natural frequencies must be finite and > 0 rad/s",
                );
            }
            if !(zeta[j].is_finite() && zeta[j] >= 0.0) {
                return bad("actuator zeta", zeta[j], "damping ratios must be finite and >= 0");
            }
            if q_min[j].is_nan() || q_max[j].is_nan() || q_min[j] >= q_max[j] {
                return bad("actuator q_min", q_min[j], "angle limits need q_min < q_max");
            }
            if rate_max[j].is_nan() || rate_max[j] <= 0.0 {
                return bad("actuator rate_max", rate_max[j], "rate limits must be > 0");
            }
        }
        Ok(Self {
            damping: (0..nj).map(|j| -2.0 * zeta[j] * omega[j]).collect(),
            stiffness: omega.iter().map(|w| -w * w).collect(),
            q_min: q_min.to_vec(),
            q_max: q_max.to_vec(),
            rate_max: rate_max.to_vec(),
        })
    }

    /// Number of joints.
    pub fn len(&self) -> usize {
        self.damping.len()
    }

    /// Whether there are no joints.
    pub fn is_empty(&self) -> bool {
        self.damping.is_empty()
    }

    /// Joint accelerations at (q, qdot) for the command `qc` (clipped to the
    /// angle limits here), into `out`.
    pub fn accelerations(&self, q: &[f64], qd: &[f64], qc: &[f64], out: &mut [f64]) -> CoreResult<()> {
        let nj = self.len();
        for (name, v) in [("q", q), ("qdot", qd), ("q_command", qc)] {
            check_len(name, v, nj, 1)?;
            check_finite(name, v)?;
        }
        check_len("qddot", out, nj, 1)?;
        for j in 0..nj {
            let c = qc[j].clamp(self.q_min[j], self.q_max[j]);
            let a = self.damping[j] * qd[j] + self.stiffness[j] * (q[j] - c);
            let stop = (qd[j] >= self.rate_max[j] && a > 0.0)
                || (qd[j] <= -self.rate_max[j] && a < 0.0)
                || (q[j] >= self.q_max[j] && qd[j] >= 0.0 && a > 0.0)
                || (q[j] <= self.q_min[j] && qd[j] <= 0.0 && a < 0.0);
            out[j] = if stop { 0.0 } else { a };
        }
        Ok(())
    }

    /// Whether a joint below its rate limit r at (q, qdot) (by more than
    /// the fraction `riding` of r) could reach it within a step of `dt`
    /// whose commands take the values `commands` (each clipped to the angle
    /// limits). Until it engages |qdot| <= r, so the law's |qddot| <= 2 zeta
    /// w r + w^2 (|q - q_c| + dt r) over the step; the joint is counted if
    /// |qdot| + 1.5 dt times that bound (half again for a Runge-Kutta step's
    /// stages) reaches r.
    pub fn may_engage(
        &self,
        q: &[f64],
        qd: &[f64],
        commands: &[&[f64]],
        dt: f64,
        riding: f64,
    ) -> CoreResult<bool> {
        let nj = self.len();
        check_len("q", q, nj, 1)?;
        check_len("qdot", qd, nj, 1)?;
        for c in commands {
            check_len("q_command", c, nj, 1)?;
        }
        if !(dt.is_finite() && dt > 0.0) {
            return Err(CoreError::InvalidArgument {
                name: "dt",
                value: dt,
                rule: "the step must be finite and > 0 s",
            });
        }
        for j in 0..nj {
            let r = self.rate_max[j];
            if !r.is_finite() || qd[j].abs() >= r * (1.0 - riding) {
                continue;
            }
            let gap = commands
                .iter()
                .map(|c| (q[j] - c[j].clamp(self.q_min[j], self.q_max[j])).abs())
                .fold(0.0, f64::max);
            let bound = -self.damping[j] * r - self.stiffness[j] * (gap + dt * r);
            if qd[j].abs() + 1.5 * dt * bound >= r {
                return Ok(true);
            }
        }
        Ok(false)
    }

    /// (q, qdot) kept inside the limits after a step: the rate clipped, an
    /// outward rate at an angle limit zeroed, the angle clipped.
    pub fn limit(&self, q: &mut [f64], qd: &mut [f64]) {
        for j in 0..self.len().min(q.len()).min(qd.len()) {
            let mut r = qd[j].clamp(-self.rate_max[j], self.rate_max[j]);
            if (q[j] >= self.q_max[j] && r > 0.0) || (q[j] <= self.q_min[j] && r < 0.0) {
                r = 0.0;
            }
            qd[j] = r;
            q[j] = q[j].clamp(self.q_min[j], self.q_max[j]);
        }
    }
}
