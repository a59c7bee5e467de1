//! The records of the thesis's figures: the numbers each figure shows, as
//! [`crate::reproduce`] computes them and `figures::thesis` draws them.
//!
//! ```
//! use wecstudy::reproduce::records::HeaveCase;
//! let case = HeaveCase { title: "Regular wave".into(), t: vec![0.0, 0.1], eta: vec![0.0, 0.1], heave: vec![0.0, 0.05] };
//! assert_eq!(case.t.len(), case.heave.len());
//! ```

/// Fig. 2.6: a wave spectrum and one elevation record drawn from it.
#[derive(Debug, Clone)]
pub struct SpectrumRecord {
    /// Significant wave height Hs (m).
    pub hs: f64,
    /// Energy period Te (s).
    pub te: f64,
    /// Peak period Tp (s) (from Te through the spectrum's shape).
    pub tp: f64,
    /// Name of the spectral shape, e.g. `JONSWAP γ = 3.3`.
    pub shape: String,
    /// Angular frequencies ω [rad/s].
    pub omega: Vec<f64>,
    /// One-sided spectral density S(ω) [m²·s/rad].
    pub density: Vec<f64>,
    /// Times of the record (s).
    pub t: Vec<f64>,
    /// Surface elevation η(t) at the buoy (m).
    pub eta: Vec<f64>,
    /// Seed of the random phases.
    pub seed: u64,
}

/// A heave record with the surface elevation at the buoy (figs. 4.1 and 4.2).
#[derive(Debug, Clone)]
pub struct HeaveCase {
    /// Panel title: the sea state, e.g. `Regular wave H = 2.26 m, T = 8 s`.
    pub title: String,
    /// Times (s).
    pub t: Vec<f64>,
    /// Surface elevation η at the buoy (m).
    pub eta: Vec<f64>,
    /// Heave displacement of the buoy q₃ (m).
    pub heave: Vec<f64>,
}

/// Fig. 4.3: oscillator velocity and flywheel velocities (scaled to the oscillator's).
#[derive(Debug, Clone)]
pub struct DrivetrainVelocities {
    /// Sea state, e.g. `regular wave H = 2.26 m, T = 8 s`.
    pub sea: String,
    /// Times (s).
    pub t: Vec<f64>,
    /// Oscillator velocity ẋ_osc [m/s].
    pub oscillator: Vec<f64>,
    /// Each flywheel's angular velocity times its scale (r_pin / u), in m/s, with its label.
    pub flywheels: Vec<(String, Vec<f64>)>,
    /// How the flywheel speeds were scaled, e.g. `ω_fw · r_pin / u`.
    pub scaling: String,
    /// Share of the generator energy drawn while the clutch was free (section 2.4).
    pub freewheel_share: f64,
    /// The flywheels' speed limit scaled as they are (ω_max r_pin / u), m/s.
    pub speed_limit: f64,
    /// The speed limit's brake power (curtailed, not converted) at each time, kW.
    pub brake_kw: Vec<f64>,
    /// Energy curtailed by the brake over the averaging window, J.
    pub curtailed_energy_j: f64,
    /// Time over the window with a flywheel held at the limit, s.
    pub time_at_speed_limit_s: f64,
}

/// Fig. 4.4: accuracy and cost of the integrator against its tolerance.
#[derive(Debug, Clone)]
pub struct ToleranceStudy {
    /// Absolute tolerances studied (rtol = atol / 10, as in the thesis).
    pub atol: Vec<f64>,
    /// RMS error of ẋ_osc against the reference, regular wave [m/s].
    pub rms_regular: Vec<f64>,
    /// RMS error of ẋ_osc against the reference, irregular sea [m/s].
    pub rms_irregular: Vec<f64>,
    /// Wall-clock run time, regular wave (s).
    pub time_regular: Vec<f64>,
    /// Wall-clock run time, irregular sea (s).
    pub time_irregular: Vec<f64>,
    /// The reference tolerance, e.g. `atol 1e-10, rtol 1e-11`.
    pub reference: String,
    /// Simulated duration of each run (s).
    pub duration: f64,
}

/// Fig. 4.5: the heave radiation force from state-space models against the exact convolution.
#[derive(Debug, Clone)]
pub struct RadiationForces {
    /// Sea state or motion that drove the force, for the title.
    pub motion: String,
    /// Times (s).
    pub t: Vec<f64>,
    /// Each approximation's force (N) with its label (e.g. `2-state fit`).
    pub models: Vec<(String, Vec<f64>)>,
    /// The direct convolution of K(t) with the velocity history (N).
    pub exact: Vec<f64>,
}

/// Fig. 4.6: heave (and heave velocity) with and without phase control, mean powers in the legend.
#[derive(Debug, Clone)]
pub struct ControlComparison {
    /// Sea state, for the title.
    pub sea: String,
    /// Times (s).
    pub t: Vec<f64>,
    /// Heave without control (m).
    pub heave_without: Vec<f64>,
    /// Heave with phase control (m).
    pub heave_with: Vec<f64>,
    /// Heave velocity without control [m/s].
    pub velocity_without: Vec<f64>,
    /// Heave velocity with phase control [m/s].
    pub velocity_with: Vec<f64>,
    /// Mean power without control (W).
    pub power_without: f64,
    /// Mean power with phase control (W).
    pub power_with: f64,
    /// Which power: `electrical` or `mechanical`.
    pub power_kind: String,
}

/// Fig. 4.7: mean mechanical power against period and against height, damping vs phase control.
#[derive(Debug, Clone)]
pub struct PowerCurves {
    /// Wave height of the period sweep (m).
    pub height: f64,
    /// Periods (s).
    pub periods: Vec<f64>,
    /// Optimal linear damping, power against period (W).
    pub damping_vs_period: Vec<f64>,
    /// Phase control with the thesis's threshold [2.60] and the PTO's damping, power
    /// against period (W).
    pub phase_vs_period: Vec<f64>,
    /// Phase control with threshold and damping tuned jointly, power against period (W).
    pub tuned_vs_period: Vec<f64>,
    /// Wave period of the height sweep (s).
    pub period: f64,
    /// Heights (m).
    pub heights: Vec<f64>,
    /// Optimal linear damping, power against height (W).
    pub damping_vs_height: Vec<f64>,
    /// Phase control with the thesis's threshold [2.60] and the PTO's damping, power
    /// against height (W).
    pub phase_vs_height: Vec<f64>,
    /// Phase control with threshold and damping tuned jointly, power against height (W).
    pub tuned_vs_height: Vec<f64>,
    /// `regular waves` or `irregular seas (H = Hs, T = Te)`.
    pub waves: String,
}

/// Large motions: linear against nonlinear hydrostatics on the built-in buoy (ideal PTO) —
/// mean power against H at T = 8 s (fig. 4.7's lower panel) and the design wave's heave.
#[derive(Debug, Clone)]
pub struct HydrostaticsComparison {
    /// Wave period of the height sweep, s.
    pub period: f64,
    /// Heights, m.
    pub heights: Vec<f64>,
    /// Optimal linear damping: linear and nonlinear hydrostatics, W.
    pub damping: [Vec<f64>; 2],
    /// Latching with threshold and damping tuned: linear and nonlinear, W.
    pub tuned: [Vec<f64>; 2],
    /// The heave record's sea state, for the title.
    pub sea: String,
    /// Times of the heave record, s.
    pub t: Vec<f64>,
    /// Surface elevation at the buoy, m.
    pub eta: Vec<f64>,
    /// Heave with latching by [2.60]: linear and nonlinear, m.
    pub heave: [Vec<f64>; 2],
}

/// Predictive latching against its horizon (issue 28): the AR forecast's goodness of fit
/// against the lead time for each γ, and the mean power against the planning horizon.
#[derive(Debug, Clone)]
pub struct PredictionHorizon {
    /// Significant wave height Hs (m) of the seas.
    pub hs: f64,
    /// Energy period Te (s) of the seas.
    pub te: f64,
    /// Lead times of the forecast, in Te.
    pub lead_periods: Vec<f64>,
    /// (γ, goodness of fit at each lead time) per JONSWAP sea.
    pub accuracy: Vec<(f64, Vec<f64>)>,
    /// Planning horizons, in Te.
    pub horizon_periods: Vec<f64>,
    /// Mean power of predictive latching (AR) at each horizon (W).
    pub power_ar: Vec<f64>,
    /// Mean power with perfect prediction at each horizon (W).
    pub power_perfect: Vec<f64>,
    /// Mean power of the threshold rule [2.60] on the same record (W).
    pub power_threshold: f64,
    /// The non-causal bound of latching on the same record (W).
    pub power_bound: f64,
}

/// The fig. 4.6 case with the predictive controller: heave records per strategy.
#[derive(Debug, Clone)]
pub struct PredictiveHeave {
    /// The sea state, for the title.
    pub sea: String,
    /// Times (s).
    pub t: Vec<f64>,
    /// Surface elevation η at the buoy (m).
    pub eta: Vec<f64>,
    /// (strategy, mean mechanical power W, heave q₃ m) per run.
    pub cases: Vec<(String, f64, Vec<f64>)>,
    /// The non-causal bound of latching in the same wave (W).
    pub power_bound: f64,
}
