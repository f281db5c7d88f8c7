//! What the page does in each animation frame: a small state machine over what has changed.
//!
//! The page reports what happens ([`Scheduler::changed`], [`Scheduler::input`],
//! [`Scheduler::crossings_wanted`], [`Scheduler::redraw_wanted`]) and asks, in each frame
//! callback, what to do ([`Scheduler::frame`]). It then does that one piece of [`Work`] and asks
//! for another frame if the answer says so. The rules, in order:
//!
//! 1. A changed design is evaluated (and drawn) once per frame at most. A slider's input is
//!    evaluated at once when this frame has not evaluated yet, so the frame being made shows
//!    it; otherwise it waits for the next frame. A burst of events costs one evaluation.
//! 2. A sweep filled in over frames ([`crate::metrics::progressive`]) takes the frames after
//!    that, one budget each, but never a frame that has already evaluated an input.
//! 3. Then, one per frame: the watched crossings a view asked for when it came near, and the
//!    near views to be drawn from the current results.
//! 4. Then the speeds a drag's thinned sweep left out ([`crate::metrics::thinned`]): in a frame
//!    with nothing else to do, once the design has been still for [`FILL_QUIET_MS`].
//! 5. Last, the bottoming speeds (about a sweep's cost): only in a frame with nothing else to
//!    do, and only once the design has been still for [`BOTTOMING_QUIET_MS`]. Computed
//!    between two input events of a drag, they delayed the next input's frame by 4–5 ms
//!    (benches/page.rs).
//! 6. Then the verdict panel's comfort-limited speeds and emergency delay (a bisection of
//!    crossings per lane, one lane per frame): under the same conditions as the bottoming
//!    speeds ([`VERDICT_QUIET_MS`] of stillness, a frame with nothing else to do), after them.
//!
//! The scheduler holds no clock: every call that needs the time takes it (ms, any origin).
//!
//! ```
//! use hump::design::scheduler::{Input, Pending, Scheduler, Work};
//! let mut s = Scheduler::default();
//! // A slider moves: evaluate at once, and ask for a frame.
//! assert_eq!(s.input(0.0), Input::ComputeNow { request_frame: true });
//! // A second event in the same frame waits.
//! assert_eq!(s.input(5.0), Input::Deferred { request_frame: false });
//! let f = s.frame(16.0, Pending::default());
//! assert_eq!(f.work, Work::Idle); // this frame had its evaluation: the deferred one is next
//! assert!(f.request_frame);
//! assert_eq!(s.frame(33.0, Pending::default()).work, Work::Compute);
//! ```

/// How long the design must be still before the bottoming speeds are computed, ms. A quarter
/// of a second is not noticed after a drag ends.
pub const BOTTOMING_QUIET_MS: f64 = 250.0;

/// How long the design must be still before a drag's thinned sweep is filled in, ms: long
/// enough that a drag's events (a few per frame to one every few frames) do not set it off
/// between two of them, short enough that the whole grid shows as soon as the hand rests.
pub const FILL_QUIET_MS: f64 = 120.0;

/// How long the design must be still before the verdict's comfort-limited speeds and delay
/// are computed, ms (as the bottoming speeds: they cost about as much).
pub const VERDICT_QUIET_MS: f64 = BOTTOMING_QUIET_MS;

/// What a frame does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Work {
    /// Evaluate the design and draw every near view.
    Compute,
    /// Run the sweep in progress for a budget and redraw what it changed.
    Progress,
    /// Simulate the watched crossings (a view of them came near while they were stale).
    Crossings,
    /// Draw the near views from the current results.
    Draw,
    /// Sweep the speeds a drag's thinned sweep left out, and merge them in.
    Fill,
    /// Compute the bottoming speeds.
    Bottoming,
    /// Compute one lane's comfort-limited speed and emergency delay (the verdict panel).
    Verdict,
    /// Nothing.
    Idle,
}

/// What is still to be done outside the scheduler's own flags, as the page sees it at the
/// start of a frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Pending {
    /// A sweep is being filled in over frames and is not complete.
    pub progress: bool,
    /// A drag's thinned sweep has speeds left to fill in.
    pub fill: bool,
    /// The bottoming speeds are to be computed (and no sweep in progress will give them).
    pub bottoming: bool,
    /// The verdict panel's crossing speeds are to be computed (and the panel is near).
    pub verdict: bool,
}

/// The answer to a frame callback.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Frame {
    /// What to do in this frame.
    pub work: Work,
    /// Ask for another frame afterwards (work remains, or is waiting for its moment).
    pub request_frame: bool,
}

/// The answer to an input event (a slider or the profile drag).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Input {
    /// Evaluate and draw now: this frame has not evaluated yet.
    ComputeNow {
        /// Ask for a frame (none is pending).
        request_frame: bool,
    },
    /// This frame has evaluated already: the next frame will.
    Deferred {
        /// Ask for a frame (none is pending).
        request_frame: bool,
    },
}

/// The page's frame scheduling state (see the module documentation).
#[derive(Clone, Debug)]
pub struct Scheduler {
    frame_pending: bool,
    needs_compute: bool,
    needs_crossings: bool,
    needs_draw: bool,
    /// An evaluation (or a frame's worth of work) has run since the last frame callback.
    computed_since_frame: bool,
    /// When the design last changed, ms.
    last_change_ms: f64,
    /// The last change came from a slider's input or the profile drag (a change that goes
    /// on), not from a control that changes once.
    live: bool,
}

impl Default for Scheduler {
    /// A page that has not been drawn yet: the first frame evaluates.
    fn default() -> Scheduler {
        Scheduler {
            frame_pending: false,
            needs_compute: true,
            needs_crossings: false,
            needs_draw: false,
            computed_since_frame: false,
            last_change_ms: f64::NEG_INFINITY,
            live: false,
        }
    }
}

impl Scheduler {
    /// Marks a frame as asked for; true if the caller must ask the browser for one (none was
    /// pending).
    pub fn request_frame(&mut self) -> bool {
        !std::mem::replace(&mut self.frame_pending, true)
    }

    /// The design changed (any control): evaluate in the next frame. True: ask for a frame.
    pub fn changed(&mut self, now_ms: f64) -> bool {
        self.last_change_ms = now_ms;
        self.live = false;
        self.needs_compute = true;
        self.request_frame()
    }

    /// A slider's input or the profile drag changed the design: evaluate at once if this frame
    /// has not, else in the next frame.
    pub fn input(&mut self, now_ms: f64) -> Input {
        self.last_change_ms = now_ms;
        self.live = true;
        if self.computed_since_frame {
            self.needs_compute = true;
            Input::Deferred {
                request_frame: self.request_frame(),
            }
        } else {
            self.needs_compute = false;
            self.computed_since_frame = true;
            Input::ComputeNow {
                request_frame: self.request_frame(),
            }
        }
    }

    /// The page evaluated outside a frame callback (at start, or on a control that cannot
    /// wait): nothing is owed.
    pub fn computed(&mut self) {
        self.needs_compute = false;
    }

    /// A view of the watched crossings came near while they were stale. True: ask for a
    /// frame.
    pub fn crossings_wanted(&mut self) -> bool {
        self.needs_crossings = true;
        self.request_frame()
    }

    /// A view came near while stale. True: ask for a frame.
    pub fn redraw_wanted(&mut self) -> bool {
        self.needs_draw = true;
        self.request_frame()
    }

    /// The design is being moved: the last change was a slider's input or the profile drag
    /// (the page then thins its sweep, see [`crate::metrics::thinned`]).
    pub fn live(&self) -> bool {
        self.live
    }

    /// An evaluation is owed (the benchmark waits on it).
    pub fn compute_owed(&self) -> bool {
        self.needs_compute
    }

    /// A frame callback at `now_ms`: what to do in it.
    pub fn frame(&mut self, now_ms: f64, pending: Pending) -> Frame {
        self.frame_pending = false;
        let busy = std::mem::take(&mut self.computed_since_frame);
        let work = if self.needs_compute {
            if busy {
                // This frame already has its evaluation (an input handled at once).
                Work::Idle
            } else {
                self.needs_compute = false;
                Work::Compute
            }
        } else if pending.progress {
            if busy {
                Work::Idle
            } else {
                Work::Progress
            }
        } else if std::mem::take(&mut self.needs_crossings) {
            Work::Crossings
        } else if std::mem::take(&mut self.needs_draw) {
            Work::Draw
        } else if pending.fill && !busy && now_ms - self.last_change_ms >= FILL_QUIET_MS {
            Work::Fill
        } else if pending.bottoming && !busy && now_ms - self.last_change_ms >= BOTTOMING_QUIET_MS {
            Work::Bottoming
        } else if pending.verdict && !busy && now_ms - self.last_change_ms >= VERDICT_QUIET_MS {
            Work::Verdict
        } else {
            Work::Idle
        };
        if matches!(
            work,
            Work::Compute | Work::Progress | Work::Fill | Work::Bottoming | Work::Verdict
        ) {
            self.computed_since_frame = true;
        }
        let more = match work {
            Work::Compute | Work::Progress => true,
            // A deferred evaluation, a sweep, the bottoming or the verdict's speeds still to
            // come (these wait for a frame of their own).
            Work::Idle | Work::Crossings | Work::Draw => {
                self.needs_compute
                    || pending.progress
                    || pending.fill
                    || pending.bottoming
                    || pending.verdict
            }
            // The bottoming or verdict's speeds may be next.
            Work::Fill => pending.bottoming || pending.verdict,
            // The verdict's speeds may be next; after a lane of them, the other may be.
            Work::Bottoming | Work::Verdict => pending.verdict,
        };
        Frame {
            work,
            request_frame: more && self.request_frame(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(s: &mut Scheduler, t: f64, progress: bool, bottoming: bool) -> Frame {
        s.frame(
            t,
            Pending {
                progress,
                bottoming,
                verdict: false,
                fill: false,
            },
        )
    }

    #[test]
    fn the_verdict_waits_for_stillness_comes_after_bottoming_and_takes_a_frame_per_lane() {
        let mut s = Scheduler::default();
        s.computed();
        // The page's state: bottoming to do, two lanes of the verdict to do.
        let (mut bottoming, mut lanes) = (true, 2);
        assert!(matches!(s.input(1000.0), Input::ComputeNow { .. }));
        let mut t = 1000.0;
        let mut done = Vec::new();
        let mut asked = true;
        while asked && t < 2000.0 {
            t += 16.7;
            let f = s.frame(
                t,
                Pending {
                    progress: false,
                    bottoming,
                    verdict: lanes > 0,
                    fill: false,
                },
            );
            match f.work {
                Work::Bottoming => bottoming = false,
                Work::Verdict => {
                    assert!(!bottoming, "bottoming first");
                    lanes -= 1;
                }
                Work::Idle => {}
                other => panic!("unexpected {other:?}"),
            }
            if f.work != Work::Idle {
                assert!(t - 1000.0 >= VERDICT_QUIET_MS, "{:?} at {t}", f.work);
                done.push((f.work, t));
            }
            asked = f.request_frame;
        }
        let works: Vec<Work> = done.iter().map(|d| d.0).collect();
        assert_eq!(works, [Work::Bottoming, Work::Verdict, Work::Verdict]);
        // One lane per frame, each a frame of its own (a free frame between).
        assert!(done.windows(2).all(|w| w[1].1 - w[0].1 > 20.0), "{done:?}");
        assert!(!asked, "nothing left: the page goes quiet");
        // An input puts it off again, for the quiet time.
        lanes = 1;
        assert!(matches!(s.input(3000.0), Input::ComputeNow { .. }));
        let p = Pending {
            progress: false,
            bottoming: false,
            verdict: lanes > 0,
            fill: false,
        };
        assert_eq!(s.frame(3010.0, p).work, Work::Idle);
        assert_eq!(s.frame(3100.0, p).work, Work::Idle);
        assert_eq!(s.frame(3260.0, p).work, Work::Verdict);
    }

    #[test]
    fn a_drag_evaluates_once_per_frame_at_once_when_it_can() {
        let mut s = Scheduler::default();
        s.computed();
        // Events of a drag, one per frame, each dispatched before the frame callback.
        for i in 0..10 {
            let t = 16.7 * f64::from(i);
            assert!(matches!(s.input(t), Input::ComputeNow { .. }), "event {i}");
            let f = frame(&mut s, t + 1.0, false, true);
            assert_eq!(
                f.work,
                Work::Idle,
                "the frame after an event has had its evaluation"
            );
            assert!(f.request_frame, "the bottoming speeds are still to come");
        }
        // Two events in one frame: the second waits for the next frame, which evaluates.
        assert!(matches!(s.input(200.0), Input::ComputeNow { .. }));
        assert!(matches!(s.input(201.0), Input::Deferred { .. }));
        assert_eq!(frame(&mut s, 205.0, false, false).work, Work::Idle);
        assert_eq!(frame(&mut s, 222.0, false, false).work, Work::Compute);
        assert!(!s.compute_owed());
    }

    #[test]
    fn bottoming_waits_for_stillness_and_a_free_frame() {
        let mut s = Scheduler::default();
        s.computed();
        assert!(matches!(s.input(1000.0), Input::ComputeNow { .. }));
        assert_eq!(frame(&mut s, 1010.0, false, true).work, Work::Idle);
        let mut t = 1010.0;
        let mut at = None;
        while t < 2000.0 {
            t += 16.7;
            let f = frame(&mut s, t, false, true);
            if f.work == Work::Bottoming {
                at = Some(t);
                assert!(!f.request_frame);
                break;
            }
            assert!(
                f.request_frame,
                "it keeps asking until the bottoming speeds are done"
            );
        }
        let at = at.expect("the bottoming speeds are computed once the design is still");
        assert!(at - 1000.0 >= BOTTOMING_QUIET_MS && at - 1000.0 < BOTTOMING_QUIET_MS + 17.0);
    }

    #[test]
    fn progress_takes_free_frames_before_crossings_and_draws() {
        let mut s = Scheduler::default();
        assert_eq!(frame(&mut s, 0.0, true, false).work, Work::Compute);
        s.crossings_wanted();
        s.redraw_wanted();
        assert_eq!(
            frame(&mut s, 16.0, true, false).work,
            Work::Idle,
            "busy frame"
        );
        assert_eq!(frame(&mut s, 33.0, true, false).work, Work::Progress);
        assert_eq!(frame(&mut s, 50.0, true, false).work, Work::Idle);
        // The sweep is done: the crossings, then the draw, one per frame.
        assert_eq!(frame(&mut s, 66.0, false, false).work, Work::Crossings);
        assert_eq!(frame(&mut s, 83.0, false, false).work, Work::Draw);
        let f = frame(&mut s, 100.0, false, false);
        assert_eq!(f.work, Work::Idle);
        assert!(!f.request_frame, "nothing left: the page goes quiet");
    }

    #[test]
    fn a_frame_is_asked_for_once() {
        let mut s = Scheduler::default();
        assert!(s.changed(0.0));
        assert!(!s.changed(1.0), "already pending");
        assert!(!s.redraw_wanted());
        let f = frame(&mut s, 16.0, false, false);
        assert_eq!(f.work, Work::Compute);
        assert!(f.request_frame);
    }

    #[test]
    fn a_thinned_sweep_is_filled_in_once_the_drag_rests_before_bottoming() {
        let mut s = Scheduler::default();
        s.computed();
        let pending = |fill, bottoming| Pending {
            progress: false,
            fill,
            bottoming,
            verdict: false,
        };
        // A drag: live, and nothing is filled in while its events come one per frame.
        for i in 0..10 {
            let t = 1000.0 + 16.7 * f64::from(i);
            assert!(matches!(s.input(t), Input::ComputeNow { .. }));
            assert!(s.live());
            let f = s.frame(t + 8.0, pending(true, true));
            assert_eq!(f.work, Work::Idle);
            assert!(f.request_frame, "the fill is still to come");
        }
        let last = 1000.0 + 16.7 * 9.0;
        let mut t = last + 8.0;
        let mut fill = true;
        let mut seen = Vec::new();
        while t < last + 1000.0 {
            t += 16.7;
            let f = s.frame(t, pending(fill, true));
            if f.work == Work::Fill {
                assert!(
                    t - last >= FILL_QUIET_MS && t - last < FILL_QUIET_MS + 17.0,
                    "{t}"
                );
                fill = false;
                assert!(f.request_frame, "the bottoming speeds come after it");
            }
            if f.work != Work::Idle {
                seen.push(f.work);
            }
            if f.work == Work::Bottoming {
                break;
            }
        }
        assert_eq!(seen, [Work::Fill, Work::Bottoming]);
        // A control that changes once (a preset, a number typed) is not live.
        assert!(s.changed(5000.0));
        assert!(!s.live());
    }
}
