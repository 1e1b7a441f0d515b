//! The steps of one DWA cycle ([`Dwa::compute`](super::LocalPlanner::compute)): the window's
//! samples, the critics' per-cycle preparation, the rollout passes with their checks and raw
//! scores, and the winner's poses.

use super::*;

/// The output of a cycle that has not chosen anything yet: zero twist, braking.
pub(super) fn nothing_chosen() -> DwaOutput {
    DwaOutput {
        twist: Twist::ZERO,
        braking: true,
        admissible: 0,
        sampled: 0,
        illegal: IllegalCounts::default(),
        score: 0.0,
        clearance: 0.0,
        start_clearance: 0.0,
    }
}

impl Dwa {
    /// Step 1: the dynamic window around `current` and its speed and yaw-rate samples.
    pub(super) fn sample_window(&mut self, current: Twist) {
        let l = self.limits;
        let ((vlo, vhi), (wlo, whi)) = self.window(current);
        axis_samples(vlo, vhi, current.v, l.v_res, l.max_v_n, &mut self.v_samples);
        axis_samples(
            wlo,
            whi,
            current.omega,
            l.w_res,
            l.max_w_n,
            &mut self.w_samples,
        );
    }
}

/// Step 2's second half: each critic with a non-zero weight prepares for the cycle.
pub(super) fn prepare_critics(
    critics: &mut [Box<dyn Critic>],
    weights: &[f64; CRITIC_COUNT],
    cycle: &CycleContext,
) {
    for (critic, &w) in critics.iter_mut().zip(weights) {
        if w != 0.0 {
            critic.prepare(cycle);
        }
    }
}

/// The rollout that meets a predicted mover latest when the robot is committed: (hit time,
/// speed, [`goal_gap`] of its end, twist). Of rollouts that meet it at the same time the
/// slowest is kept, and of those (a standing robot's turns in place, say) the one ending
/// nearest the goal, facing it, so the robot turns toward its way out rather than by the
/// samples' order.
pub(super) type Escape = Option<(f64, f64, f64, Twist)>;

/// Whether a committed rollout at `twist` meeting a mover at `hit` and ending `gap` from the
/// goal ([`goal_gap`]) is a better escape than `best`.
pub(super) fn better_escape(best: Escape, hit: f64, twist: Twist, gap: f64) -> bool {
    let v = twist.v.abs();
    best.is_none_or(|(t, bv, bgap, _)| hit > t || (hit == t && (v < bv || (v == bv && gap < bgap))))
}

/// Squared distance (m^2) to `goal` from the point `reach` metres ahead of `end`: nearer
/// the goal and facing it is less.
pub(super) fn goal_gap(end: Pose, reach: f64, goal: (f64, f64)) -> f64 {
    let (s, c) = end.theta.sin_cos();
    (end.x + reach * c - goal.0).powi(2) + (end.y + reach * s - goal.1).powi(2)
}

/// The committed robot's way out at full acceleration, while it is slower than a predicted
/// mover (then speeding up is how it gets out of the way, which no constant-speed rollout
/// shows): of the yaw-rate samples whose ramp up to `v_max`
/// ([`RolloutCtx::ramp_hit_time`]) meets no mover over the horizon and on straight after it,
/// the one ending nearest the goal, as the next command.
pub(super) fn ramp_escape(
    ctx: &RolloutCtx<'_>,
    limits: &Limits,
    w_samples: &[f64],
    v0: f64,
    goal: (f64, f64),
) -> Option<Twist> {
    let l = limits;
    if !ctx.circle_speed.iter().any(|&s| v0 < s) {
        return None;
    }
    let mut best: Escape = None;
    for &w in w_samples {
        if let Some((t, end)) = ctx.ramp_hit_time(v0, w, l.accel, l.v_max, l.steps) {
            let twist = Twist::new((v0 + l.accel * l.dt).min(l.v_max), w);
            let gap = goal_gap(end, l.radius, goal);
            if t.is_infinite() && better_escape(best, t, twist, gap) {
                best = Some((t, twist.v.abs(), gap, twist));
            }
        }
    }
    best.map(|(_, _, _, twist)| twist)
}

/// Step 3's state: the samples, the buffers a rollout fills and the critics that score it,
/// borrowed from the [`Dwa`] beside the cycle's [`RolloutCtx`].
pub(super) struct Samples<'s> {
    pub(super) limits: Limits,
    pub(super) start: Pose,
    /// The sub-goal (world metres), for the committed escape's tie-break.
    pub(super) goal: (f64, f64),
    pub(super) horizon: f64,
    pub(super) v_samples: &'s [f64],
    pub(super) w_samples: &'s [f64],
    pub(super) unit: &'s mut Vec<[f64; 4]>,
    pub(super) circle_min2: &'s mut Vec<f64>,
    pub(super) evals: &'s mut Vec<Evaluation>,
    pub(super) critics: &'s [Box<dyn Critic>],
    pub(super) weights: &'s [f64; CRITIC_COUNT],
}

impl Samples<'_> {
    /// Step 3: roll out, check and score every sample, and choose by eq. 11; a second time
    /// without the stopping check when that left nothing admissible (no rollout can stop
    /// safely: the robot is committed after all, and its rollouts are followed on straight).
    /// Returns the chosen sample (index into the evaluations, score) and the escape: the
    /// committed rollout that meets a predicted mover latest (hit time, twist).
    pub(super) fn choose(
        &mut self,
        ctx: &mut RolloutCtx<'_>,
        out: &mut DwaOutput,
    ) -> (Option<(usize, f64)>, Escape) {
        let mut escape: Escape = None;
        let mut chosen = None;
        for _pass in 0..2 {
            self.pass(ctx, out, &mut escape);
            chosen = evaluate(self.evals, &CriticScores(*self.weights));
            if chosen.is_some() || !ctx.stop_check {
                break;
            }
            ctx.stop_check = false;
            ctx.committed = true;
        }
        (chosen, escape)
    }

    /// One pass over the samples, yaw rate outer (the unit offsets are per yaw rate): every
    /// evaluation written, `out`'s counts from zero.
    fn pass(&mut self, ctx: &mut RolloutCtx<'_>, out: &mut DwaOutput, escape: &mut Escape) {
        let (l, v_samples, w_samples) = (self.limits, self.v_samples, self.w_samples);
        let nw = w_samples.len();
        out.admissible = 0;
        out.illegal = IllegalCounts::default();
        self.evals.clear();
        self.evals
            .resize(v_samples.len() * nw, Evaluation::UNSCORED);
        for (iw, &omega) in w_samples.iter().enumerate() {
            unit_offsets(
                self.start.theta,
                omega,
                l.step_dt,
                l.steps,
                &ctx.lookup,
                self.unit,
            );
            for (iv, &v) in v_samples.iter().enumerate() {
                let e = self.sample(ctx, v, omega, escape);
                match e.illegal {
                    Some(reason) => out.illegal.count(reason),
                    None => out.admissible += 1,
                }
                self.evals[iv * nw + iw] = e;
            }
        }
        out.sampled = self.evals.len();
    }

    /// One sample: its rollout (noting an escape when committed), the stopping check of eq. 9
    /// and, when admissible, the critics' raw scores.
    fn sample(
        &mut self,
        ctx: &mut RolloutCtx<'_>,
        v: f64,
        omega: f64,
        escape: &mut Escape,
    ) -> Evaluation {
        let l = self.limits;
        let stop = stopping_distance(v, l.accel, l.dt);
        let ro = ctx.run(v, omega, self.unit, self.circle_min2);
        if ctx.committed && ro.hit_time.is_finite() {
            let twist = Twist::new(v, omega);
            let gap = goal_gap(ro.end, self.limits.radius, self.goal);
            if better_escape(*escape, ro.hit_time, twist, gap) {
                *escape = Some((ro.hit_time, v.abs(), gap, twist));
            }
        }
        let free_distance = if ro.illegal.is_none() {
            v.abs() * self.horizon + ro.end_margin
        } else {
            0.0
        };
        let mut illegal = ro.illegal;
        if illegal.is_none()
            && !(stop <= free_distance && omega.abs() <= (2.0 * free_distance * l.yaw_accel).sqrt())
        {
            illegal = Some(IllegalReason::CannotStop);
        }
        let twist = Twist::new(v, omega);
        let mut raw = CriticScores::default();
        if illegal.is_none() {
            let t = Trajectory {
                twist,
                end: ro.end,
                clearance: ro.clearance,
                time_to_collision: ro.time_to_collision,
            };
            for ((r, critic), &w) in raw.0.iter_mut().zip(self.critics).zip(self.weights) {
                if w != 0.0 {
                    *r = critic.score(&t);
                }
            }
        }
        Evaluation {
            twist,
            illegal,
            end: ro.end,
            clearance: ro.clearance,
            free_distance,
            raw,
            score: 0.0,
        }
    }
}

/// Step 4's poses: the winning `twist` rolled out again from `start` into `best` (start first),
/// through `unit`.
pub(super) fn trace_best(
    limits: &Limits,
    start: Pose,
    twist: Twist,
    lookup: &rollout::FieldLookup<'_>,
    unit: &mut Vec<[f64; 4]>,
    best: &mut Vec<Pose>,
) {
    let l = limits;
    let (v, omega) = (twist.v, twist.omega);
    unit_offsets(start.theta, omega, l.step_dt, l.steps, lookup, unit);
    best.push(start);
    for (k, &[ux, uy, _, _]) in unit.iter().enumerate() {
        best.push(Pose::new(
            start.x + v * ux,
            start.y + v * uy,
            normalize_angle(start.theta + omega * l.step_dt * (k + 1) as f64),
        ));
    }
}
