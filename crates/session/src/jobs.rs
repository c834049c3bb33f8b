//! Work a session does in the background, a fixed share per frame: the run fingerprint of the
//! experiment and a speed sweep.

use carausius_plot::SweepPoint;
use carausius_sim::sweep::{self, SweepRun};
use carausius_sim::trace::Fingerprinter;
use carausius_sim::{GaitMetrics, Scenario};

/// Time steps per frame for the fingerprint (about 2 ms of a frame in the page): a 10 s
/// fingerprint takes four frames.
pub const FINGERPRINT_STEPS: u64 = 2500;
/// Time steps per frame for the sweep (about 3 ms of a frame in the page).
pub const SWEEP_STEPS: u64 = 4000;

/// The run fingerprint of an experiment, being computed.
#[derive(Clone, Debug)]
pub struct FingerprintJob {
    run: Option<Fingerprinter>,
    value: Option<u64>,
}

impl FingerprintJob {
    pub fn new(scenario: &Scenario) -> FingerprintJob {
        FingerprintJob {
            run: Fingerprinter::new(scenario).ok(),
            value: None,
        }
    }

    /// Takes up to `steps` time steps of the fingerprint's run.
    pub fn work(&mut self, steps: u64) {
        if let Some(run) = self.run.as_mut()
            && let Some(v) = run.advance(steps)
        {
            self.value = Some(v);
            self.run = None;
        }
    }

    pub fn value(&self) -> Option<u64> {
        self.value
    }

    pub fn progress(&self) -> f64 {
        match (&self.run, self.value) {
            (_, Some(_)) => 1.0,
            (Some(r), None) => r.progress(),
            (None, None) => 0.0,
        }
    }
}

/// A speed sweep of an experiment at the speeds of [`sweep::SPEEDS`], each run
/// [`sweep::PAGE_RUN`] s and measured from [`sweep::SETTLE`] s on (as the CLI's `sweep`
/// default).
#[derive(Clone, Debug)]
pub struct SweepJob {
    base: Scenario,
    speeds: Vec<f64>,
    next: usize,
    current: Option<SweepRun>,
    points: Vec<SweepPoint>,
}

impl SweepJob {
    /// What the sweep does, in words (the page's hint).
    pub fn hint() -> String {
        let v = sweep::speeds(sweep::SPEEDS);
        format!(
            "Runs the current experiment at {}, {}, … {} mm/s ({} s each, measured from {} s) in the background and draws stance and swing duration and the tripod coordination strength against speed, as Graham (1972) did for the stick insect.",
            v[0],
            v[1],
            v[v.len() - 1],
            sweep::PAGE_RUN,
            sweep::SETTLE
        )
    }

    pub fn new(scenario: &Scenario) -> SweepJob {
        SweepJob {
            base: Scenario {
                duration: sweep::PAGE_RUN,
                ..scenario.clone()
            },
            speeds: sweep::speeds(sweep::SPEEDS),
            next: 0,
            current: None,
            points: Vec::new(),
        }
    }

    /// Takes up to about `steps` time steps of the sweep's runs.
    pub fn work(&mut self, mut steps: u64) {
        while steps > 0 && !self.done() {
            let speed = self.speeds[self.next];
            let run = match self.current.as_mut() {
                Some(r) => r,
                None => match SweepRun::new(&self.base, speed, sweep::SETTLE) {
                    Ok(r) => self.current.insert(r),
                    Err(_) => {
                        self.next += 1;
                        continue;
                    }
                },
            };
            let chunk = steps.min(1000);
            steps -= chunk;
            if let Some(m) = run.advance(chunk) {
                self.points.push(sweep_point(speed, &m));
                self.current = None;
                self.next += 1;
            }
        }
    }

    /// The runs done, and how many there are.
    pub fn progress(&self) -> (usize, usize) {
        (self.next, self.speeds.len())
    }

    pub fn done(&self) -> bool {
        self.next >= self.speeds.len()
    }

    pub fn points(&self) -> &[SweepPoint] {
        &self.points
    }
}

/// Points of a sweep for its figure.
fn sweep_point(speed: f64, m: &GaitMetrics) -> SweepPoint {
    SweepPoint {
        speed,
        group: String::new(),
        swing: m.swing_duration,
        stance: m.stance_duration,
        tcs: m.tcs,
    }
}
