//! The K-Kd stability map from eigenvalues against the simulated one on the same grid
//! (`examples/sweeps/stability_K_Kd.toml`, which measures both, and `linear_K_Kd.toml`, eigenvalues alone).
//!
//! They agree wherever the linearized loop's slowest mode is faster than the run: |abscissa| > 1/20 s. Where it
//! is slower the 20 s run cannot tell, and that is where they differ: a mode growing at 0.043 1/s (K = 100 N/m,
//! K_d = 300) has not yet grown to the divergence bound, and a stable loop whose slowest mode decays over
//! hundreds of seconds (soft cables, large K_d) lets the moving reference's error past it. The lower edge in K_d
//! is the same, or one grid step apart.

use cablerobot_integration_tests::workspace;
use cablesim::study::{Plan, RunRow, RunStatus};

fn rows(spec: &str) -> (Plan, Vec<RunRow>) {
    let plan = Plan::from_file(&workspace().join("examples/sweeps").join(spec), None).unwrap();
    let rows = plan.execute(0..plan.runs(), 0, &|_| {}).unwrap();
    assert_eq!(rows.len() as u64, plan.runs());
    (plan, rows)
}

fn metric(plan: &Plan, name: &str) -> usize {
    plan.metrics.iter().position(|m| m.name == name).unwrap()
}

#[test]
fn the_linear_k_kd_map_agrees_with_the_simulated_one_wherever_the_run_is_long_enough_to_tell() {
    let (plan, simulated) = rows("stability_K_Kd.toml");
    let (diverged, abscissa) = (metric(&plan, "diverged_at"), metric(&plan, "abscissa"));
    let horizon = 1.0 / plan.stop;
    let mut differ = vec![];
    for r in &simulated {
        let a = r.metric(abscissa).expect("every run is linearized");
        let (runs_stable, linear_stable) = (r.metric(diverged).is_none(), a < 0.0);
        if runs_stable != linear_stable {
            assert!(
                a.abs() < horizon,
                "K = {}, Kd = {}: the run and the eigenvalues differ at abscissa {a}",
                r.values[0],
                r.values[1]
            );
            differ.push((r.values[0], r.values[1], a));
        }
    }
    assert!(differ.len() <= 10, "{differ:?}");
    // The lower edge in Kd at each K: the smallest stable Kd by each, at most one grid step apart.
    let kd_values = plan.parameters[1].values.grid().unwrap().to_vec();
    let k_values = plan.parameters[0].values.grid().unwrap().to_vec();
    for (i, k) in k_values.iter().enumerate() {
        let at = |j: usize| &simulated[i * kd_values.len() + j];
        let lowest = |stable: &dyn Fn(&RunRow) -> bool| (0..kd_values.len()).find(|&j| stable(at(j)));
        let by_runs = lowest(&|r: &RunRow| r.metric(diverged).is_none()).unwrap();
        let by_eigenvalues = lowest(&|r: &RunRow| r.metric(abscissa).unwrap() < 0.0).unwrap();
        assert!(
            by_runs.abs_diff(by_eigenvalues) <= 1,
            "K = {k}: lower edge Kd {} by runs, {} by eigenvalues",
            kd_values[by_runs],
            kd_values[by_eigenvalues]
        );
    }
    // The same eigenvalues from the spec of linear metrics alone, which runs no simulation.
    let (linear_plan, linear) = rows("linear_K_Kd.toml");
    let alone = metric(&linear_plan, "abscissa");
    for (a, b) in simulated.iter().zip(&linear) {
        assert_eq!(a.values, b.values);
        assert_eq!(a.metric(abscissa), b.metric(alone), "{:?}", a.values);
        assert_eq!((b.status, b.measured.as_ref().unwrap().end_time), (RunStatus::Ok, 0.0));
    }
}
