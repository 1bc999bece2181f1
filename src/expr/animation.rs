//! Animation: easing curves, timelines of keyframed expression states
//! (morphing between them), and a natural blink, all deterministic.
//!
//! Because a state's curves are linear in its intensities, the state
//! `(1 − s) A + s B` ([`Expression::mix`]) is the morph of A into B at s:
//! its surface is the same blend of theirs.

use std::fmt;
use std::str::FromStr;

use crate::expr::{Expression, Name};

/// Why an animation was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum AnimationError {
    #[error("unknown easing {0:?}: use linear, ease, ease-in, ease-out, ease-in-out or cubic-bezier(x1, y1, x2, y2)")]
    UnknownEasing(String),
    #[error("cubic-bezier({0}): x1 and x2 must lie in [0, 1] and every number be finite")]
    BadBezier(String),
    #[error("a timeline needs at least one keyframe")]
    NoKeyframes,
    #[error("keyframe {index} is at time {time}; times must be finite and increase from one keyframe to the next")]
    BadTime { index: usize, time: f64 },
    #[error("{what} is {value}; it must be finite and positive")]
    BadDuration { what: &'static str, value: f64 },
}

/// How a morph moves from 0 to 1 over its time: CSS's named timing
/// functions and its `cubic-bezier`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Easing {
    Linear,
    /// `cubic-bezier(0.25, 0.1, 0.25, 1)`.
    Ease,
    /// `cubic-bezier(0.42, 0, 1, 1)`.
    EaseIn,
    /// `cubic-bezier(0, 0, 0.58, 1)`.
    EaseOut,
    /// `cubic-bezier(0.42, 0, 0.58, 1)`.
    EaseInOut,
    /// The curve from (0, 0) to (1, 1) with control points (x1, y1), (x2, y2).
    CubicBezier(f64, f64, f64, f64),
}

impl Easing {
    fn control_points(self) -> Option<(f64, f64, f64, f64)> {
        match self {
            Easing::Linear => None,
            Easing::Ease => Some((0.25, 0.1, 0.25, 1.0)),
            Easing::EaseIn => Some((0.42, 0.0, 1.0, 1.0)),
            Easing::EaseOut => Some((0.0, 0.0, 0.58, 1.0)),
            Easing::EaseInOut => Some((0.42, 0.0, 0.58, 1.0)),
            Easing::CubicBezier(a, b, c, d) => Some((a, b, c, d)),
        }
    }

    /// The eased progress at `x` (clamped to [0, 1]): for a Bézier easing,
    /// `y(t)` where `x(t) = x`, with `x(t) = 3(1−t)² t x1 + 3(1−t) t² x2 + t³`
    /// (and `y` alike), solved by Newton's method with bisection as a guard.
    pub fn at(self, x: f64) -> f64 {
        let x = if x.is_nan() { 0.0 } else { x.clamp(0.0, 1.0) };
        let Some((x1, y1, x2, y2)) = self.control_points() else { return x };
        let bezier =
            |t: f64, p1: f64, p2: f64| 3.0 * (1.0 - t).powi(2) * t * p1 + 3.0 * (1.0 - t) * t * t * p2 + t.powi(3);
        let slope = |t: f64, p1: f64, p2: f64| {
            3.0 * (1.0 - t).powi(2) * p1 + 6.0 * (1.0 - t) * t * (p2 - p1) + 3.0 * t * t * (1.0 - p2)
        };
        let (mut lo, mut hi, mut t) = (0.0, 1.0, x);
        for _ in 0..32 {
            let err = bezier(t, x1, x2) - x;
            if err.abs() < 1e-12 {
                break;
            }
            if err > 0.0 {
                hi = t;
            } else {
                lo = t;
            }
            let d = slope(t, x1, x2);
            let newton = t - err / d;
            t = if d.abs() > 1e-9 && newton > lo && newton < hi { newton } else { 0.5 * (lo + hi) };
        }
        bezier(t, y1, y2)
    }
}

impl FromStr for Easing {
    type Err = AnimationError;

    /// `linear`, `ease`, `ease-in`, `ease-out`, `ease-in-out` or
    /// `cubic-bezier(x1, y1, x2, y2)`, ignoring case and spaces.
    fn from_str(text: &str) -> Result<Self, AnimationError> {
        let t: String = text.chars().filter(|c| !c.is_whitespace()).collect::<String>().to_ascii_lowercase();
        Ok(match t.as_str() {
            "linear" => Easing::Linear,
            "ease" => Easing::Ease,
            "ease-in" => Easing::EaseIn,
            "ease-out" => Easing::EaseOut,
            "ease-in-out" => Easing::EaseInOut,
            _ => {
                let inner = t
                    .strip_prefix("cubic-bezier(")
                    .and_then(|r| r.strip_suffix(')'))
                    .ok_or_else(|| AnimationError::UnknownEasing(text.to_string()))?;
                let bad = || AnimationError::BadBezier(inner.to_string());
                let n: Vec<f64> =
                    inner.split(',').map(|v| v.parse::<f64>().map_err(|_| bad())).collect::<Result<_, _>>()?;
                let [x1, y1, x2, y2] = n[..] else { return Err(bad()) };
                if !n.iter().all(|v| v.is_finite()) || !(0.0..=1.0).contains(&x1) || !(0.0..=1.0).contains(&x2) {
                    return Err(bad());
                }
                Easing::CubicBezier(x1, y1, x2, y2)
            }
        })
    }
}

impl fmt::Display for Easing {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Easing::Linear => f.write_str("linear"),
            Easing::Ease => f.write_str("ease"),
            Easing::EaseIn => f.write_str("ease-in"),
            Easing::EaseOut => f.write_str("ease-out"),
            Easing::EaseInOut => f.write_str("ease-in-out"),
            Easing::CubicBezier(a, b, c, d) => write!(f, "cubic-bezier({a}, {b}, {c}, {d})"),
        }
    }
}

/// A state to reach at a time (seconds), by the easing of the way there.
#[derive(Clone, Debug, PartialEq)]
pub struct Keyframe {
    pub time: f64,
    pub state: Expression,
    /// How the morph from the previous keyframe runs (unused on the first).
    pub easing: Easing,
}

/// Keyframes in time order; between two, the state morphs from one to the
/// next by the later one's easing. Before the first keyframe the state is
/// the first's; after the last, the last's (or, looping, the timeline again).
#[derive(Clone, Debug, PartialEq)]
pub struct Timeline {
    keys: Vec<Keyframe>,
    looping: bool,
}

impl Timeline {
    /// A timeline of `keys`, whose times must be finite and increasing.
    pub fn new(keys: Vec<Keyframe>) -> Result<Self, AnimationError> {
        if keys.is_empty() {
            return Err(AnimationError::NoKeyframes);
        }
        for (index, k) in keys.iter().enumerate() {
            if !k.time.is_finite() || (index > 0 && k.time <= keys[index - 1].time) {
                return Err(AnimationError::BadTime { index: index + 1, time: k.time });
            }
        }
        Ok(Self { keys, looping: false })
    }

    /// The morph from `from` to `to` over `duration` seconds, from time 0.
    pub fn morph(from: Expression, to: Expression, duration: f64, easing: Easing) -> Result<Self, AnimationError> {
        if !(duration.is_finite() && duration > 0.0) {
            return Err(AnimationError::BadDuration { what: "the morph's duration", value: duration });
        }
        Timeline::new(vec![
            Keyframe { time: 0.0, state: from, easing: Easing::Linear },
            Keyframe { time: duration, state: to, easing },
        ])
    }

    /// This timeline, played again and again from its first keyframe.
    pub fn looping(mut self, looping: bool) -> Self {
        self.looping = looping;
        self
    }

    pub fn keys(&self) -> &[Keyframe] {
        &self.keys
    }

    /// The time from the first keyframe to the last.
    pub fn duration(&self) -> f64 {
        self.keys[self.keys.len() - 1].time - self.keys[0].time
    }

    /// The state at time t.
    pub fn sample(&self, t: f64) -> Expression {
        let (first, last) = (&self.keys[0], &self.keys[self.keys.len() - 1]);
        let mut t = if t.is_nan() { first.time } else { t };
        if self.looping && self.duration() > 0.0 && t > last.time {
            t = first.time + (t - first.time).rem_euclid(self.duration());
        }
        if t <= first.time {
            return first.state.clone();
        }
        if t >= last.time {
            return last.state.clone();
        }
        let next = self.keys.partition_point(|k| k.time <= t);
        let (a, b) = (&self.keys[next - 1], &self.keys[next]);
        let s = b.easing.at((t - a.time) / (b.time - a.time));
        Expression::mix(&a.state, &b.state, s)
    }
}

/// A natural blink, seeded: blinks start at random intervals (1 s plus an
/// exponential wait of mean 2.8 s, so about 16 a minute, as people at rest),
/// one in eight is followed by a second 0.35 s later; each closes in 80 ms,
/// stays shut 30 ms and opens in 170 ms. The same seed gives the same blinks,
/// drawn in order from time 0, for a clock that never jumps by more than
/// [`BLINK_REDRAW_AFTER`].
#[derive(Clone, Debug)]
pub struct Blinker {
    rng: fastrand::Rng,
    /// Start times of the blinks drawn so far, increasing (the last
    /// [`BLINKS_KEPT`] at most).
    starts: Vec<f64>,
    /// Where the next wait is counted from: the last blink drawn, or where
    /// the draw started again after a jump.
    from: f64,
}

/// A blink's closing, shut and opening times, in seconds.
pub const BLINK_PHASES: [f64; 3] = [0.08, 0.03, 0.17];

/// The longest stretch of time (s) the blinker draws its blinks through: a
/// clock that jumps further past the last blink (a page woken after a day,
/// or a hostile `tick(1e308)`) draws again from a minute before the new
/// time. Drawing through every blink in between took time and memory in
/// proportion to the jump (`tick(2³²)` ran wasm out of memory).
pub const BLINK_REDRAW_AFTER: f64 = 3600.0;

/// The clock's range, in seconds either side of 0 (about 31 700 years):
/// times beyond it have no blinks, and the JS API refuses them. Within it
/// f64 seconds resolve a blink's phases to 0.1 ms, and it holds the clocks
/// a page uses (`performance.now() / 1000`, and `Date.now() / 1000`, now
/// about 1.8e9).
pub const BLINK_TIME_LIMIT: f64 = 1e12;

/// How many blink starts the blinker keeps: about two hours of them.
pub const BLINKS_KEPT: usize = 2048;

impl Blinker {
    pub fn new(seed: u64) -> Self {
        Self { rng: fastrand::Rng::with_seed(seed), starts: Vec::new(), from: 0.0 }
    }

    fn draw_until(&mut self, t: f64) {
        if t - self.from > BLINK_REDRAW_AFTER {
            self.starts.clear();
            self.from = t - 60.0;
        }
        while self.starts.last().is_none_or(|&s| s <= t) {
            let wait = 1.0 - 2.8 * (1.0 - self.rng.f64()).ln();
            self.from += wait;
            self.starts.push(self.from);
            if self.rng.f64() < 0.125 {
                self.from += 0.35;
                self.starts.push(self.from);
            }
        }
        if self.starts.len() > BLINKS_KEPT {
            self.starts.drain(..self.starts.len() - BLINKS_KEPT / 2);
        }
    }

    /// The start times of the blinks before t (those drawn and kept: see
    /// [`BLINK_REDRAW_AFTER`] and [`BLINKS_KEPT`]); none for a t that is
    /// not finite or beyond [`BLINK_TIME_LIMIT`].
    pub fn blinks_before(&mut self, t: f64) -> &[f64] {
        if !(t.is_finite() && t.abs() <= BLINK_TIME_LIMIT) {
            return &[];
        }
        self.draw_until(t);
        let n = self.starts.partition_point(|&s| s < t);
        &self.starts[..n]
    }

    /// How closed the eyes are at time t (seconds from 0), from 0 to 1.
    pub fn sample(&mut self, t: f64) -> f64 {
        let [close, shut, open] = BLINK_PHASES;
        let Some(&start) = self.blinks_before(t).last() else { return 0.0 };
        let since = t - start;
        let smooth = |x: f64| x * x * (3.0 - 2.0 * x);
        if since < close {
            smooth(since / close)
        } else if since < close + shut {
            1.0
        } else if since < close + shut + open {
            1.0 - smooth((since - close - shut) / open)
        } else {
            0.0
        }
    }

    /// `state` with a blink (AU45) at time t on top: the larger of its own
    /// blink and the blinker's.
    pub fn apply(&mut self, state: &Expression, t: f64) -> Expression {
        let blink = Name::by_name("au45").expect("AU45 is a name");
        let b = self.sample(t).max(state.intensity(blink));
        let mut out = state.clone();
        if b > 0.0 {
            out.set(blink, b).expect("a blink is in [0, 1]");
        }
        out
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    #[test]
    fn easings_run_from_0_to_1_and_match_css() {
        for e in [Easing::Linear, Easing::Ease, Easing::EaseIn, Easing::EaseOut, Easing::EaseInOut] {
            assert!(e.at(0.0).abs() < 1e-9 && (e.at(1.0) - 1.0).abs() < 1e-9, "{e}");
            assert_eq!(e.to_string().parse::<Easing>().unwrap(), e);
            // Monotone for these.
            let ys: Vec<f64> = (0..=100).map(|k| e.at(k as f64 / 100.0)).collect();
            assert!(ys.windows(2).all(|w| w[1] >= w[0] - 1e-12), "{e}");
        }
        // ease-in-out is symmetric: y(1 − x) = 1 − y(x).
        for x in [0.1, 0.3, 0.45] {
            assert!((Easing::EaseInOut.at(1.0 - x) - (1.0 - Easing::EaseInOut.at(x))).abs() < 1e-9);
        }
        // By hand: ease-in at t = 0.5 has x = 3·0.25·0.5·0.42 + 3·0.5·0.25 + 0.125 = 0.6575,
        // y = 3·0.5·0.25 + 0.125 = 0.5.
        assert!((Easing::EaseIn.at(0.6575) - 0.5).abs() < 1e-9);
        // cubic-bezier(0, 0, 1, 1) is the line.
        let line: Easing = " Cubic-Bezier(0, 0, 1, 1) ".parse().unwrap();
        assert!((line.at(0.37) - 0.37).abs() < 1e-9);
        assert!(matches!("bounce".parse::<Easing>(), Err(AnimationError::UnknownEasing(_))));
        assert!(matches!("cubic-bezier(1.5, 0, 1, 1)".parse::<Easing>(), Err(AnimationError::BadBezier(_))));
        assert!(matches!("cubic-bezier(0, 0, 1)".parse::<Easing>(), Err(AnimationError::BadBezier(_))));
    }

    fn state(text: &str) -> Expression {
        Expression::parse(text).unwrap()
    }

    #[test]
    fn a_timeline_morphs_between_its_keyframes() {
        let key = |time, text: &str, easing| Keyframe { time, state: state(text), easing };
        let tl = Timeline::new(vec![
            key(1.0, "", Easing::Linear),
            key(2.0, "smile", Easing::Linear),
            key(4.0, "smile:0.5, blink", Easing::EaseIn),
        ])
        .unwrap();
        let smile = Name::by_name("smile").unwrap();
        let blink = Name::by_name("blink").unwrap();
        assert_eq!(tl.sample(0.0), Expression::neutral(), "before the first key");
        assert!((tl.sample(1.25).intensity(smile) - 0.25).abs() < 1e-12, "linear");
        assert_eq!(tl.sample(2.0).intensity(smile), 1.0);
        let s = Easing::EaseIn.at(0.5);
        let mid = tl.sample(3.0);
        assert!((mid.intensity(smile) - (1.0 - 0.5 * s)).abs() < 1e-12);
        assert!((mid.intensity(blink) - s).abs() < 1e-12);
        assert_eq!(tl.sample(9.0), state("smile:0.5, blink"), "after the last key");
        let looped = tl.clone().looping(true);
        assert_eq!(looped.sample(5.25), tl.sample(2.25));
        let err = Timeline::new(vec![key(1.0, "", Easing::Linear), key(1.0, "smile", Easing::Linear)]);
        assert_eq!(err, Err(AnimationError::BadTime { index: 2, time: 1.0 }));
        assert_eq!(Timeline::new(Vec::new()), Err(AnimationError::NoKeyframes));
        assert!(Timeline::morph(state(""), state("smile"), f64::NAN, Easing::Linear).is_err());
    }

    #[test]
    fn the_blinker_is_natural_and_deterministic() {
        let mut a = Blinker::new(7);
        let starts = a.blinks_before(600.0).to_vec();
        // About 16 a minute over ten minutes, each at least 0.35 s apart.
        assert!((120..=200).contains(&starts.len()), "{} blinks in 10 min", starts.len());
        assert!(starts.windows(2).all(|w| w[1] - w[0] >= 0.35 - 1e-12));
        // Same seed, same blinks, whatever order it is asked in.
        let mut b = Blinker::new(7);
        assert_eq!(b.sample(starts[3] + 0.09), 1.0, "shut 90 ms in");
        assert_eq!(b.blinks_before(600.0), &starts[..]);
        assert_ne!(Blinker::new(8).blinks_before(600.0), &starts[..]);
        // Closing, shut, opening, open.
        let t0 = starts[0];
        assert_eq!(a.sample(t0 - 1e-6), 0.0);
        assert!((a.sample(t0 + 0.04) - 0.5).abs() < 1e-9, "half closed halfway through closing");
        assert_eq!(a.sample(t0 + 0.1), 1.0);
        assert!(a.sample(t0 + 0.2) > 0.0 && a.sample(t0 + 0.2) < 1.0);
        if starts[1] - t0 > 0.3 {
            assert_eq!(a.sample(t0 + 0.29), 0.0);
        }
        let blinked = a.apply(&state("smile"), t0 + 0.1);
        assert_eq!(blinked, state("smile, au45"));
    }

    #[test]
    fn a_clock_that_jumps_costs_no_more_than_a_minute_of_blinks() {
        let mut a = Blinker::new(7);
        a.blinks_before(10.0);
        // Years on, and beyond f64's resolution of a blink: no draw through
        // the time between, nothing kept of it.
        for t in [4294967296.0, 1.8e9, 1e12, 1e13, 1e308, -1e308] {
            let starts = a.blinks_before(t).to_vec();
            assert!(starts.len() <= 40, "{t}: {} blinks kept", starts.len());
            assert!(starts.iter().all(|s| (t - s).abs() <= 60.0), "{t}: blinks from before the jump");
            assert!((0.0..=1.0).contains(&a.sample(t)));
        }
        assert!(a.blinks_before(1e13).is_empty() && a.blinks_before(f64::NAN).is_empty());
        // A clock of seconds since 1970 (`Date.now() / 1000`) blinks as any other.
        let mut d = Blinker::new(5);
        let now = 1.8e9;
        let blinks = d.blinks_before(now + 60.0).iter().filter(|&&s| s > now).count();
        assert!((8..=30).contains(&blinks), "{blinks} blinks in the minute after {now} s");
        // After a jump the blinks are as natural: about 16 a minute.
        let mut b = Blinker::new(9);
        b.blinks_before(1e6);
        let after = b.blinks_before(1e6 + 600.0).iter().filter(|&&s| s > 1e6).count();
        assert!((120..=200).contains(&after), "{after} blinks in the 10 min after a jump");
        // Hours of ticking keep a bounded list.
        let mut c = Blinker::new(3);
        for k in 0..20_000 {
            c.blinks_before(k as f64 * 3.0);
        }
        assert!(c.blinks_before(60_000.0).len() <= BLINKS_KEPT);
    }
}
