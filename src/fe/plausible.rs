//! Physical ranges of a test condition and the consistency of a finished
//! run (docs/fe.md, "Plausibility thresholds"). A value far outside what a
//! linear friction tester does (100 MPa, 1e9 mm/s, an elastic slip of a
//! kilometre) makes the solver run something else than the test: a step
//! dropped, a contact that opens, a friction force that never develops.
//! These checks refuse such a value before the run, and a run whose end
//! state does not match its program after it.

use super::{FrictionLaw, StepSummary, TestProgram};

/// Plausible nominal contact pressure, MPa. Tyre contact pressures are
/// 0.2-1 MPa for cars and up to about 3 MPa for trucks and aircraft (the
/// campaign grid: 0.4-1.6 MPa); 10 MPa is the limit of the command line
/// (`treadwear simulate --pressure`) as well, and at 100 MPa the mesh folds
/// in the loading step.
pub const PRESSURE_RANGE_MPA: [f64; 2] = [0.01, 10.0];

/// Plausible sliding velocity, mm/s: a linear friction tester slides at
/// 0.01-3000 mm/s (the campaign grid: 10-3000); 1e5 mm/s is the limit of
/// the command line as well. The rig's own, tighter limit is that the
/// counter surface reaches the velocity on its aluminium run-up (see
/// [`check_program`]).
pub const VELOCITY_RANGE_MM_S: [f64; 2] = [1e-3, 1e5];

/// Largest friction coefficient. Rubber on dry abrasive paper reaches 1-2
/// (the campaign: 0.8-1.0); above 3 the value is not a friction coefficient
/// (a percentage or a force by mistake).
pub const MAX_MU: f64 = 3.0;

/// Largest elastic slip of the bilinear law (Eq. 45), mm. The regularised
/// stick must be short against the 1-1.5 mm element length of the contact
/// surface and the 100-200 mm sliding tracks (the default: 0.05 mm); with
/// g_crit = 1e6 mm the block never slides and F_T is 0.01 instead of 32
/// N/mm.
pub const MAX_G_CRIT_MM: f64 = 1.0;

/// Smallest sliding velocity over the regularisation velocity of the tanh
/// law (Eq. 46): at v = 3 eps the friction is tanh(3) = 99.5 % of μ; a
/// larger eps lowers the friction force of the whole sliding step.
pub const MIN_V_OVER_EPS: f64 = 3.0;

/// Largest relative difference between the normal force at the end of a
/// loaded step and p·A. The load is controlled (Σ N = p·A is an equation
/// of the solve), so a converged increment holds it to the Newton
/// tolerance; a larger difference is a contact that opened.
pub const MAX_LOAD_DEVIATION: f64 = 0.01;

/// A number as typed: exponent form for large and small ones (1e6, not
/// 1000000).
fn short(v: f64) -> String {
    if v != 0.0 && (v.abs() >= 1e5 || v.abs() < 1e-3) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// Check p, v, μ and the friction regularisation; the error names the
/// flag, the value found and the range.
pub fn check_condition(
    pressure_mpa: f64,
    velocity_mm_s: f64,
    mu_sp: f64,
    friction: &FrictionLaw,
) -> Result<(), (&'static str, String, String)> {
    let [plo, phi] = PRESSURE_RANGE_MPA;
    if !(plo..=phi).contains(&pressure_mpa) {
        return Err((
            "--pressure",
            pressure_mpa.to_string(),
            format!("the nominal pressure must lie in {plo}..{phi} MPa (tyre contact pressures are 0.2-3 MPa); give p in MPa"),
        ));
    }
    let [vlo, vhi] = VELOCITY_RANGE_MM_S;
    if !(vlo..=vhi).contains(&velocity_mm_s) {
        return Err((
            "--velocity",
            velocity_mm_s.to_string(),
            format!("the sliding velocity must lie in {vlo}..{vhi} mm/s (a linear friction tester slides at up to 3000 mm/s); give v in mm/s"),
        ));
    }
    if !(0.0..=MAX_MU).contains(&mu_sp) {
        return Err((
            "--mu",
            mu_sp.to_string(),
            format!("the sand-paper friction coefficient must lie in 0..{MAX_MU} (rubber on abrasive paper: 0.8-2)"),
        ));
    }
    match *friction {
        FrictionLaw::Bilinear { g_crit_mm } => {
            if !(g_crit_mm > 0.0 && g_crit_mm <= MAX_G_CRIT_MM) {
                return Err((
                    "--friction",
                    format!("bilinear:{}", short(g_crit_mm)),
                    format!("the elastic slip g_crit must lie in (0, {MAX_G_CRIT_MM}] mm (default 0.05 mm): a longer one keeps the block from sliding"),
                ));
            }
        }
        FrictionLaw::Tanh { eps_mm_s } => {
            if !(eps_mm_s > 0.0 && velocity_mm_s >= MIN_V_OVER_EPS * eps_mm_s) {
                return Err((
                    "--friction",
                    format!("tanh:{}", short(eps_mm_s)),
                    format!(
                        "the regularisation velocity must be > 0 and at most v / {MIN_V_OVER_EPS} = {} mm/s, so that sliding reaches 99.5 % of mu",
                        velocity_mm_s / MIN_V_OVER_EPS
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// The rig can run the program: the counter surface reaches v on its
/// aluminium run-up (`v^2 / 2a` within `aluminium_track_mm`), so the step
/// `sliding-on-aluminum` is part of the test; μ on aluminium is plausible.
pub fn check_program(p: &TestProgram) -> Result<(), (&'static str, String, String)> {
    if !(0.0..=MAX_MU).contains(&p.mu_alu) {
        return Err((
            "mu_aluminium",
            p.mu_alu.to_string(),
            format!("the friction coefficient on aluminium must lie in 0..{MAX_MU}"),
        ));
    }
    let run_up = p.velocity_mm_s * p.velocity_mm_s / (2.0 * p.acceleration_mm_s2);
    if p.aluminium_track_mm > 0.0 && run_up >= p.aluminium_track_mm {
        return Err((
            "--velocity",
            p.velocity_mm_s.to_string(),
            format!(
                "at {} mm/s^2 the counter surface needs {run_up:.1} mm to reach it, more than the {} mm aluminium run-up \
                 of the rig, so the step sliding-on-aluminum would not run; the rig's top speed is {:.0} mm/s",
                p.acceleration_mm_s2,
                p.aluminium_track_mm,
                (2.0 * p.acceleration_mm_s2 * p.aluminium_track_mm).sqrt()
            ),
        ));
    }
    Ok(())
}

/// The end state of a run that reported no failure matches its program:
/// every planned step (`planned`, in order) ran to its end, and every step
/// after the first (they hold F_N = p·A) ends with F_N within
/// [`MAX_LOAD_DEVIATION`] of `load_n` (the contact is closed). Returns what
/// does not match.
pub fn check_run(planned: &[&str], steps: &[StepSummary], load_n: f64) -> Result<(), String> {
    let ran: Vec<&str> = steps.iter().map(|s| s.name.as_str()).collect();
    if ran != planned {
        return Err(format!(
            "the run has the steps [{}], the program [{}]",
            ran.join(", "),
            planned.join(", ")
        ));
    }
    for s in steps {
        if !s.completed {
            return Err(format!(
                "step '{}' did not reach its end (t = {:.6} s)",
                s.name, s.end_time_s
            ));
        }
    }
    for s in steps.iter().skip(1) {
        let dev = (s.normal_force_n - load_n) / load_n;
        if dev.is_nan() || dev.abs() > MAX_LOAD_DEVIATION {
            return Err(format!(
                "step '{}' ends with F_N = {:.4} N/mm against p·A = {:.4} N/mm ({:+.2} %, limit {:.0} %): the contact opened",
                s.name,
                s.normal_force_n,
                load_n,
                100.0 * dev,
                100.0 * MAX_LOAD_DEVIATION
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn summary(name: &str, f_n: f64) -> StepSummary {
        StepSummary {
            name: name.into(),
            end_time_s: 1.0,
            increments: 3,
            newton_iterations: 9,
            normal_force_n: f_n,
            tangential_force_n: 0.0,
            compression_mm: 0.4,
            center_pressure_mpa: 1.2,
            completed: true,
        }
    }

    #[test]
    fn conditions_outside_the_physical_ranges_are_refused() {
        let bil = FrictionLaw::default();
        assert!(check_condition(1.2, 100.0, 0.9, &bil).is_ok());
        assert_eq!(
            check_condition(100.0, 100.0, 0.9, &bil).unwrap_err().0,
            "--pressure"
        );
        assert_eq!(
            check_condition(1.2, 1e9, 0.9, &bil).unwrap_err().0,
            "--velocity"
        );
        assert_eq!(
            check_condition(1.2, 100.0, 90.0, &bil).unwrap_err().0,
            "--mu"
        );
        let e = check_condition(1.2, 100.0, 0.9, &FrictionLaw::Bilinear { g_crit_mm: 1e6 })
            .unwrap_err();
        assert_eq!(e.0, "--friction");
        assert_eq!(e.1, "bilinear:1e6");
        assert!(e.2.contains("(0, 1] mm"), "{}", e.2);
        assert!(check_condition(1.2, 100.0, 0.9, &FrictionLaw::Tanh { eps_mm_s: 1.0 }).is_ok());
        assert!(check_condition(1.2, 100.0, 0.9, &FrictionLaw::Tanh { eps_mm_s: 50.0 }).is_err());
    }

    #[test]
    fn a_velocity_beyond_the_run_up_is_refused() {
        let program = |v: f64| TestProgram {
            pressure_mpa: 1.2,
            velocity_mm_s: v,
            area_mm: 30.0,
            contact_preload: 0.02,
            contact_dt_s: 0.01,
            loading_dt_s: 1.0,
            acceleration_mm_s2: 49050.0,
            mu_alu: 0.35,
            mu_sp: 0.9,
            aluminium_track_mm: 100.0,
            abrasive_track_mm: 200.0,
            mu_transition_mm: 1.0,
        };
        let ok = program(3000.0);
        assert!(check_program(&ok).is_ok());
        let fast = program(5000.0);
        let e = check_program(&fast).unwrap_err();
        assert!(
            e.2.contains("sliding-on-aluminum") && e.2.contains("top speed"),
            "{}",
            e.2
        );
    }

    #[test]
    fn a_run_must_have_every_step_and_hold_the_load() {
        let names = ["contact", "loading", "ramping"];
        let good = [
            summary("contact", 0.7),
            summary("loading", 36.0),
            summary("ramping", 36.0),
        ];
        assert!(check_run(&names, &good, 36.0).is_ok());
        let e = check_run(&names, &good[..2], 36.0).unwrap_err();
        assert!(e.contains("ramping"), "{e}");
        let open = [
            summary("contact", 0.7),
            summary("loading", 36.0),
            summary("ramping", 0.0),
        ];
        let e = check_run(&names, &open, 36.0).unwrap_err();
        assert!(e.contains("contact opened") && e.contains("ramping"), "{e}");
    }
}
