//! A quick pass of the check that [`moved`](super::moved) makes of a rig's
//! states: for one set of controls, with every weight in [0, 1], bounds on
//! the displacement show most of the check's items (a curve's gap to the
//! one below at a point, a mouth triangle's facing area, the model's own
//! rules) can never fail; a state of that set then needs only the others,
//! computed with the same numbers as the whole check. Where one of those
//! fails, or the bounds prove too little, the caller runs the whole check,
//! so the verdict, and the error, are always the whole check's.
//!
//! The model's rules bounded here are [`FaceModel::new`]'s: a new rule
//! there needs its bound here (the tests compare the two on many states).
#![allow(
    clippy::neg_cmp_op_on_partial_ord,
    reason = "each bound is taken as proved only when its comparison holds: a NaN proves nothing"
)]

use glam::DVec3;

use super::{facing_area, Control, Displacement, FACING, FOLD, MOUTH_CURVES};
use crate::face::{FaceModel, COINCIDENT_TOLERANCE, CURVES, FLAT_TOLERANCE, MAX_COORDINATE, POINTS};

/// A relative margin for rounding: the whole check's sums differ from the
/// exact ones by a few units in the last place (1e-16), the bounds by as
/// little; an item is taken as safe only this far from failing.
const MARGIN: f64 = 1e-9;

/// How many sets of controls keep their plan (a morph and a blink over it
/// use two or three).
const PLANS: usize = 8;

/// The most controls a plan made for a new set takes from the last one's.
const UNION: usize = 24;

/// What a state of `controls` (each weight in [0, 1]) could fail.
#[derive(Clone, Debug)]
struct Plan {
    /// Ascending.
    controls: Vec<Control>,
    /// Whether the model's own rules (bar the midline's order, which the
    /// crossings include) hold for every such state.
    model_safe: bool,
    /// The points, `(curve, point)` from 0, whose moved place the items
    /// below read, by index.
    points: Vec<(usize, usize)>,
    /// The displacements that are not zero of the points above, by their
    /// index there: control `controls[c]`'s are `terms[starts[c]..
    /// starts[c + 1]]`. A tracker's state names most controls, and moves
    /// each point by few of them.
    terms: Vec<(usize, DVec3)>,
    starts: Vec<usize>,
    /// Gaps at risk: the points below and above.
    crossings: Vec<[usize; 2]>,
    /// Facing mouth triangles at risk: their corners, and the neutral's
    /// facing area.
    folds: Vec<([usize; 3], f64)>,
}

/// The plans of the sets of controls a rig was last asked about.
#[derive(Clone, Debug, Default)]
pub(crate) struct Guard {
    plans: Vec<Plan>,
    /// The moved points of a state, by the plan's index (scratch).
    moved: Vec<DVec3>,
}

impl Guard {
    /// Whether the face `neutral + Σ w_c D_c` surely passes the whole
    /// check: `false` means "run it", not "it fails".
    pub(crate) fn passes(
        &mut self,
        neutral: &FaceModel,
        displacements: &[Displacement],
        weights: &[(Control, f64)],
    ) -> bool {
        if !weights.iter().all(|&(_, w)| (0.0..=1.0).contains(&w)) {
            return false;
        }
        // A plan for more controls serves too (the others' weights are 0),
        // the one with the fewest terms best; the one used goes last, and
        // the one used longest ago goes first.
        let covers = |plan: &Plan| weights.iter().all(|(c, _)| plan.controls.binary_search(c).is_ok());
        let cheapest =
            self.plans.iter().enumerate().rev().filter(|(_, p)| covers(p)).min_by_key(|(_, p)| p.terms.len());
        let plan = match cheapest.map(|(k, _)| k) {
            Some(k) => self.plans.remove(k),
            None => {
                if self.plans.len() == PLANS {
                    self.plans.remove(0);
                }
                // With the last set's controls where that stays small: a
                // stream of weights that come and go (a tracked face's) then
                // finds its plan again.
                let mut taken: Vec<bool> = Control::all().map(|c| weights.iter().any(|w| w.0 == c)).collect();
                if let Some(last) = self.plans.last().filter(|p| p.controls.len() + weights.len() <= UNION) {
                    last.controls.iter().for_each(|c| taken[c.index()] = true);
                }
                Plan::new(neutral, displacements, Control::all().filter(|c| taken[c.index()]).collect())
            }
        };
        self.plans.push(plan);
        let plan = self.plans.last().expect("pushed just above");
        if !plan.model_safe {
            return false;
        }
        // Each point as the whole check makes it: the sum from zero in the
        // weights' order (the controls', as the plan's terms are), then
        // added to the neutral point. The terms the whole check adds and
        // these skip (zero displacements, and controls the state leaves
        // at zero) are zeros, which change no sum.
        self.moved.clear();
        self.moved.resize(plan.points.len(), DVec3::ZERO);
        let mut given = weights.iter().peekable();
        for (c, terms) in plan.controls.iter().zip(plan.starts.windows(2)) {
            let Some(&(_, w)) = given.next_if(|(d, _)| d == c) else { continue };
            for &(k, d) in &plan.terms[terms[0]..terms[1]] {
                // `+= d * w` by component, as glam computes it: at the
                // webgpu build's opt-level z its operator is a call, and
                // this loop is most of a tracker's frame.
                let p = &mut self.moved[k];
                (p.x, p.y, p.z) = (p.x + d.x * w, p.y + d.y * w, p.z + d.z * w);
            }
        }
        for (p, &(j, i)) in self.moved.iter_mut().zip(&plan.points) {
            *p = neutral.curves()[j][i] + *p;
        }
        let p = &self.moved;
        // The facing area's z as `facing_area` makes it, without its length.
        let facing = |a: DVec3, b: DVec3, c: DVec3| (b - a).cross(c - a).z;
        plan.crossings.iter().all(|&[below, above]| p[above].y - p[below].y > 0.0)
            && plan.folds.iter().all(|&([a, b, c], front)| facing(p[a], p[b], p[c]) / front >= -FOLD)
    }
}

impl Plan {
    fn new(neutral: &FaceModel, displacements: &[Displacement], controls: Vec<Control>) -> Self {
        let ds: Vec<&Displacement> = controls.iter().map(|c| &displacements[c.index()]).collect();
        let at = |j: usize, i: usize| neutral.curves()[j][i];
        let mut plan = Plan {
            model_safe: model_safe(neutral, &ds),
            controls,
            points: vec![],
            terms: vec![],
            starts: vec![],
            crossings: vec![],
            folds: vec![],
        };
        // Each point once in `points`: its index there, by curve and point.
        let mut index = vec![usize::MAX; CURVES * POINTS];
        let mut point = |plan: &mut Plan, j: usize, i: usize| {
            if index[j * POINTS + i] == usize::MAX {
                index[j * POINTS + i] = plan.points.len();
                plan.points.push((j, i));
            }
            index[j * POINTS + i]
        };
        // A gap that is open can close only by the controls that narrow it.
        for j in 0..CURVES - 1 {
            for i in 0..POINTS {
                let was = at(j + 1, i).y - at(j, i).y;
                if !(was > 0.0) {
                    continue;
                }
                let (mut worst, mut size) = (was, at(j + 1, i).y.abs() + at(j, i).y.abs());
                for d in &ds {
                    let (above, below) = (d[j + 1][i].y, d[j][i].y);
                    worst += (above - below).min(0.0);
                    size += above.abs() + below.abs();
                }
                if !(worst > MARGIN * size) {
                    let pair = [point(&mut plan, j, i), point(&mut plan, j + 1, i)];
                    plan.crossings.push(pair);
                }
            }
        }
        // A facing triangle's area: the neutral's plus a part linear in the
        // weights and one quadratic, bounded by the edges' displacements.
        for j in *MOUTH_CURVES.start() - 1..*MOUTH_CURVES.end() - 1 {
            for i in 0..POINTS - 1 {
                let corners = [(j, i), (j, i + 1), (j + 1, i + 1), (j + 1, i)];
                for tri in [[0, 1, 2], [0, 2, 3]] {
                    let [a, b, c] = tri.map(|t| corners[t]);
                    let (front, whole) = facing_area(at(a.0, a.1), at(b.0, b.1), at(c.0, c.1));
                    if front.abs() <= FACING * whole {
                        continue;
                    }
                    let (e1, e2) = (at(b.0, b.1) - at(a.0, a.1), at(c.0, c.1) - at(a.0, a.1));
                    let (mut worst, mut f1_sum, mut f2_sum) = (front.abs(), 0.0, 0.0);
                    for d in &ds {
                        let (f1, f2) = (d[b.0][b.1] - d[a.0][a.1], d[c.0][c.1] - d[a.0][a.1]);
                        let linear = e1.x * f2.y - e1.y * f2.x + f1.x * e2.y - f1.y * e2.x;
                        worst += (front.signum() * linear).min(0.0);
                        f1_sum += f1.truncate().length();
                        f2_sum += f2.truncate().length();
                    }
                    worst -= f1_sum * f2_sum;
                    let scale = (e1.length() + f1_sum) * (e2.length() + f2_sum);
                    if !(worst > -FOLD * front.abs() + MARGIN * scale) {
                        let tri = [a, b, c].map(|(j, i)| point(&mut plan, j, i));
                        plan.folds.push((tri, front));
                    }
                }
            }
        }
        for d in &ds {
            plan.starts.push(plan.terms.len());
            let moving = plan.points.iter().enumerate().filter(|(_, &(j, i))| d[j][i] != DVec3::ZERO);
            plan.terms.extend(moving.map(|(k, &(j, i))| (k, d[j][i])));
        }
        plan.starts.push(plan.terms.len());
        plan
    }
}

/// Whether every face `neutral + Σ w_c d_c` (each w_c in [0, 1]) passes
/// [`FaceModel::new`]'s rules but the midline's order: every coordinate
/// finite and within [`MAX_COORDINATE`], every point in front of the
/// mirror, the size resolvable against the reach, no axis flat, no curve
/// coinciding with the one below. Each point lies within its neutral
/// place minus the sum of the displacements' negative parts and plus the
/// positive ones; the bounds of the face lie within those of these boxes.
fn model_safe(neutral: &FaceModel, ds: &[&Displacement]) -> bool {
    let (mut low, mut high) = ([DVec3::INFINITY; 2], [DVec3::NEG_INFINITY; 2]);
    let z_mirror = neutral.z_mirror();
    for j in 0..CURVES {
        for i in 0..POINTS {
            let p = neutral.curves()[j][i];
            let (mut down, mut up) = (DVec3::ZERO, DVec3::ZERO);
            for d in ds {
                down += (-d[j][i]).max(DVec3::ZERO);
                up += d[j][i].max(DVec3::ZERO);
            }
            let (lo, hi) = (p - down, p + up);
            if !(lo.abs().max(hi.abs()).max_element() <= MAX_COORDINATE * (1.0 - MARGIN)) {
                return false;
            }
            if !(lo.z - z_mirror > MARGIN * (p.z.abs() + z_mirror.abs() + down.z)) {
                return false;
            }
            // The face's least corner lies in [low[0], low[1]], its greatest in [high[0], high[1]].
            (low[0], low[1]) = (low[0].min(lo), low[1].min(hi));
            (high[0], high[1]) = (high[0].max(lo), high[1].max(hi));
        }
    }
    let least_extent = (high[0] - low[1]).max(DVec3::ZERO);
    let (least_size, most_size) =
        (least_extent.length() * (1.0 - MARGIN), (high[1] - low[0]).length() * (1.0 + MARGIN));
    let mirror = 2.0 * z_mirror;
    let corners = [low[0], low[1], high[0], high[1]];
    let reach = corners.iter().map(|c| c.abs().max_element().max((mirror - c.z).abs())).fold(0.0, f64::max);
    if !crate::pde::resolvable(least_size, reach * (1.0 + MARGIN)) {
        return false;
    }
    if !(least_extent.min_element() * (1.0 - MARGIN) >= FLAT_TOLERANCE * most_size) {
        return false;
    }
    (1..CURVES).all(|j| {
        let gap = (0..POINTS)
            .map(|i| {
                let was = neutral.curves()[j][i].distance(neutral.curves()[j - 1][i]);
                was - ds.iter().map(|d| (d[j][i] - d[j - 1][i]).length()).sum::<f64>()
            })
            .fold(f64::NEG_INFINITY, f64::max);
        gap * (1.0 - MARGIN) >= COINCIDENT_TOLERANCE * most_size
    })
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::expr::zero;
    use crate::face;

    /// The model's rules hold for no displacement, and not where some
    /// weight in [0, 1] would break one: a point pushed behind the mirror,
    /// a curve laid onto the one below, a face blown up past the largest
    /// coordinate or squashed flat.
    #[test]
    fn the_models_rules_are_bounded_by_the_displacements() {
        let james = face::builtin("james").unwrap();
        let safe = |d: &Displacement| model_safe(&james, &[d]);
        assert!(safe(&zero()));
        let mut behind = zero();
        behind[5][7].z = james.z_mirror() - james.point(6, 8).z - 0.1;
        assert!(!safe(&behind));
        let mut laid = zero();
        for (d, (below, above)) in laid[1].iter_mut().zip(james.curves()[0].iter().zip(&james.curves()[1])) {
            *d = *below - *above;
        }
        assert!(!safe(&laid));
        let mut huge = zero();
        huge[3][3].x = 2.0 * MAX_COORDINATE;
        assert!(!safe(&huge));
        let mut flat = zero();
        for (j, curve) in flat.iter_mut().enumerate() {
            for (i, d) in curve.iter_mut().enumerate() {
                d.z = -(james.curves()[j][i].z - james.point(12, 12).z);
            }
        }
        assert!(!safe(&flat));
        // Each of these, at a tenth, breaks nothing.
        let tenth = |d: &Displacement| d.iter().map(|c| c.map(|p| p * 0.1)).collect::<Displacement>();
        assert!(safe(&tenth(&laid)));
    }
}
