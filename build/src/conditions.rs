//! `cargo xtask paper-conditions [--out DIR]`: the paper's sufficient stability conditions (Lemma 1, Theorem 1,
//! Lemma 2, Theorem 3; `cablerobot::control::conditions`) for the paper's robot and gains, every quantity they
//! need printed, and over study 2's K-Kd grid (`examples/sweeps/stability_K_Kd.toml`) beside what the
//! simulations and the eigenvalues say at each point: `conditions.csv` and one figure, `conditions_K_Kd.png`.

use std::path::{Path, PathBuf};

use cablerobot::control::conditions::{evaluate, paper_case, Bounds, Conditions, Gains};
use cablerobot::scenario::paper_plant_params;
use cablesim::plot::{drawing_error, legend_row, png, Axis, Swatch};
use cablesim::study::{Plan, RunRow};
use plotters::prelude::*;

use crate::workspace_root;

/// What each verdict says at one grid point.
struct Point {
    k: f64,
    kd: f64,
    simulated: bool,
    linear: bool,
    rigid: bool,
    elastic: bool,
}

pub fn paper_conditions(args: &[String]) -> Result<(), String> {
    let out = match args {
        [] => PathBuf::from("out/paper_conditions"),
        [flag, dir] if flag == "--out" => PathBuf::from(dir),
        _ => return Err("paper-conditions [--out DIR]".into()),
    };
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let plant = paper_plant_params();
    let (b, gains) = paper_case().map_err(|e| e.to_string())?;
    let at = |g: &Gains, stiffness: f64| evaluate(&b, g, stiffness, plant.motor_inertia, plant.pulley_radius);
    let paper = at(&gains, plant.stiffness);
    print!("{}", quantities(&b, &gains, &paper));
    println!("{}", first_scale(&gains, |g| at(g, plant.stiffness)));
    let points = grid(&b, &gains, &plant)?;
    let csv = out.join("conditions.csv");
    let mut text = String::from("K,Kd,simulated_stable,linear_stable,theorem1,theorem3\n");
    for p in &points {
        text += &format!("{},{},{},{},{},{}\n", p.k, p.kd, p.simulated, p.linear, p.rigid, p.elastic);
    }
    std::fs::write(&csv, text).map_err(|e| format!("{}: {e}", csv.display()))?;
    let count = |f: &dyn Fn(&Point) -> bool| points.iter().filter(|p| f(p)).count();
    println!(
        "over study 2's {} points (K 100 N/m to 100 kN/m, Kd 3 to 3000): stable by the simulations at {}, by the eigenvalues at {}, both at {}; Theorem 1 holds at {}, Theorem 3 at {}",
        points.len(),
        count(&|p| p.simulated),
        count(&|p| p.linear),
        count(&|p| p.simulated && p.linear),
        count(&|p| p.rigid),
        count(&|p| p.elastic)
    );
    let figure = figure(&points, &out.join("conditions_K_Kd.png")).map_err(|e| e.to_string())?;
    println!("wrote {}\nwrote {}", csv.display(), figure.display());
    Ok(())
}

/// Every quantity the conditions read, and each verdict.
fn quantities(b: &Bounds, g: &Gains, c: &Conditions) -> String {
    let yes = |v: bool| if v { "holds" } else { "fails" };
    let [b0, b1, b2, b3, b4] = b.beta;
    let [s1, s2, s3, s4] = c.s;
    let [x0, x1, x2] = c.xi;
    format!(
        "the paper's robot and gains (K_P = {} I, K_V = {} I, K_I = {} I, K_d = {} I), over its reference:\n\
         \x20 eq. 5: m_ = {:.4}, m̄ = {:.4}; beta_0..4 = {b0:.4}, {b1:.4}, {b2:.4}, {b3:.4}, {b4:.4}; lambda_3 = sup |x_d''| = {:.4}; sigma_max(J^T) = {:.4}\n\
         \x20 mu = {} (the best in (0, 1/2)): s_1..4 = {s1:.4}, {s2:.4}, {s3:.4}, {s4:.4}; rho = {:.4}; lambda_1 = {:.4}, lambda_2 = {:.4}\n\
         \x20 Lemma 1 (P > 0: s_1 > 0, s_2 > 0, 0 < mu < 1/2): {}; lambda(P) in [{:.4}, {:.4}]\n\
         \x20 xi_0 = {x0:.4}, xi_1 = {x1:.4}, xi_2 = {x2:.4}: Theorem 1 needs xi_1 > 2 sqrt(xi_0 xi_2) = {:.4}: {}; its second condition {}, its third {}\n\
         \x20 Lemma 2 (K_d > I_m): {}\n\
         \x20 lambda_min(S) = min(r^3 K, r (K_d - I_m)) = {:.4e}; eq. 36: {}; lambda_min(R) = {:.4}: Theorem 3 {}\n",
        g.kp,
        g.kv,
        g.ki,
        g.kd,
        b.m_lower,
        b.m_upper,
        b.lambda3,
        b.sigma_j,
        c.mu,
        c.rho,
        c.lambda1,
        c.lambda2,
        yes(c.lemma1),
        c.p_lower,
        c.p_upper,
        2.0 * (x0 * x2).sqrt(),
        yes(c.theorem1[0]),
        yes(c.theorem1[1]),
        yes(c.theorem1[2]),
        yes(c.lemma2),
        c.s_min,
        if x1 > 0.0 {
            format!("it must exceed {:.4e}, so it {}", c.eq36_needs, yes(c.theorem3[0]))
        } else {
            "it cannot hold while xi_1 <= 0 (R is not positive definite whatever K_d)".into()
        },
        c.r_min,
        yes(c.elastic_holds()),
    )
}

/// The smallest factor on the paper's K_P, K_V and K_I (their ratios kept) at which Theorem 1 holds, and what
/// Theorem 3 then asks of the fast subsystem.
fn first_scale(g: &Gains, at: impl Fn(&Gains) -> Conditions) -> String {
    let plant = paper_plant_params();
    let (r, motor_inertia) = (plant.pulley_radius, plant.motor_inertia);
    let scaled = |s: f64| Gains { kp: g.kp * s, kv: g.kv * s, ki: g.ki * s, kd: g.kd };
    let factors = (0..=200).map(|k| 10f64.powf(k as f64 * 0.025));
    match factors.map(|s| (s, at(&scaled(s)))).find(|(_, c)| c.rigid_holds()) {
        None => "Theorem 1 holds at no factor up to 1e5 on the paper's K_P, K_V, K_I".into(),
        Some((s, c)) => format!(
            "Theorem 1 first holds with K_P, K_V, K_I {s:.3} times the paper's (ultimate bound d = {:.4} on |y|); there Theorem 3 asks for lambda_min(S) > {:.4e}, which needs K > {:.4e} N/m and K_d > {:.4e}",
            c.d,
            c.eq36_needs,
            c.eq36_needs / r.powi(3),
            c.eq36_needs / r + motor_inertia
        ),
    }
}

/// Study 2's grid: each run's simulated and linear verdicts, and the conditions at its K and Kd.
fn grid(b: &Bounds, g: &Gains, plant: &cablerobot::plant::PlantParams<4>) -> Result<Vec<Point>, String> {
    let spec = workspace_root().join("examples/sweeps/stability_K_Kd.toml");
    let plan = Plan::from_file(&spec, None).map_err(|e| e.to_string())?;
    let rows: Vec<RunRow> = plan.execute(0..plan.runs(), 0, &|_| {}).map_err(|e| e.to_string())?;
    let metric = |name: &str| {
        plan.metrics.iter().position(|m| m.name == name).ok_or(format!("{}: no metric {name}", spec.display()))
    };
    let (diverged, abscissa) = (metric("diverged_at")?, metric("abscissa")?);
    Ok(rows
        .iter()
        .map(|r| {
            let (k, kd) = (r.values[0], r.values[1]);
            let c = evaluate(b, &Gains { kd, ..*g }, k, plant.motor_inertia, plant.pulley_radius);
            Point {
                k,
                kd,
                simulated: r.metric(diverged).is_none(),
                linear: r.metric(abscissa).is_some_and(|a| a < 0.0),
                rigid: c.rigid_holds(),
                elastic: c.elastic_holds(),
            }
        })
        .collect())
}

/// The grid's cells coloured by what the runs and the eigenvalues say, the conditions' region outlined.
fn figure(points: &[Point], path: &Path) -> cablesim::Result<PathBuf> {
    let distinct = |f: fn(&Point) -> f64| {
        let mut v: Vec<f64> = points.iter().map(f).collect();
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    };
    let (ks, kds) = (distinct(|p| p.k), distinct(|p| p.kd));
    let edges = |v: &[f64]| {
        let l: Vec<f64> = v.iter().map(|x| x.log10()).collect();
        let mut e = vec![l[0] - (l[1] - l[0]) / 2.0];
        e.extend(l.windows(2).map(|w| (w[0] + w[1]) / 2.0));
        e.push(l[l.len() - 1] + (l[l.len() - 1] - l[l.len() - 2]) / 2.0);
        e
    };
    let (ex, ey) = (edges(&ks), edges(&kds));
    let (x, y) =
        (Axis::at_values(ex[0], ex[ex.len() - 1], &ks, true), Axis::at_values(ey[0], ey[ey.len() - 1], &kds, true));
    let colours = [
        (RGBColor(44, 160, 44), "stable: runs and eigenvalues"),
        (RGBColor(255, 187, 120), "runs only"),
        (RGBColor(158, 202, 225), "eigenvalues only"),
        (RGBColor(190, 190, 190), "neither"),
    ];
    let colour = |p: &Point| match (p.simulated, p.linear) {
        (true, true) => colours[0].0,
        (true, false) => colours[1].0,
        (false, true) => colours[2].0,
        (false, false) => colours[3].0,
    };
    let holds = points.iter().filter(|p| p.elastic).count();
    let title = format!(
        "K-Kd, the paper's gains: the simulations, the eigenvalues, and Theorem 3 ({} of {} points)",
        holds,
        points.len()
    );
    png(path, (1000, 820), |root| {
        let err = |e: &dyn std::fmt::Display| drawing_error(path, e);
        let (top, bottom) = root.split_vertically(760);
        let mut chart = ChartBuilder::on(&top)
            .caption(title, ("sans-serif", 18))
            .margin(15)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d(x.range(), y.range())
            .map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("plant.K [N/m]")
            .y_desc("controller.Kd")
            .x_label_formatter(&|v| x.tick_label(v))
            .y_label_formatter(&|v| y.tick_label(v))
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(|e| err(&e))?;
        let index = |v: &[f64], a: f64| v.iter().position(|b| *b == a).expect("a grid value");
        for p in points {
            let (i, j) = (index(&ks, p.k), index(&kds, p.kd));
            let cell = Rectangle::new([(ex[i], ey[j]), (ex[i + 1], ey[j + 1])], colour(p).filled());
            chart.draw_series(std::iter::once(cell)).map_err(|e| err(&e))?;
            if p.elastic {
                let inner = Rectangle::new([(ex[i], ey[j]), (ex[i + 1], ey[j + 1])], BLACK.stroke_width(3));
                chart.draw_series(std::iter::once(inner)).map_err(|e| err(&e))?;
            }
        }
        let mut entries: Vec<(Swatch, &str)> = colours.iter().map(|(c, w)| (Swatch::Block(*c), *w)).collect();
        entries.push((Swatch::Line(BLACK), "Theorem 3 holds (edged)"));
        legend_row(&bottom, &entries, path)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// At the paper's gains Lemmas 1 and 2 hold and Theorems 1 and 3 do not; Theorem 1 first holds with gains
    /// hundreds of times the paper's, and Theorem 3 then asks for stiffer cables than any.
    #[test]
    fn the_paper_gains_meet_the_lemmas_and_neither_theorem() {
        let plant = paper_plant_params();
        let (b, gains) = paper_case().unwrap();
        let at = |g: &Gains| evaluate(&b, g, plant.stiffness, plant.motor_inertia, plant.pulley_radius);
        let paper = at(&gains);
        assert!(paper.lemma1 && paper.lemma2 && !paper.rigid_holds() && !paper.elastic_holds(), "{paper:?}");
        let text = quantities(&b, &gains, &paper);
        assert!(text.contains("Lemma 1 (P > 0: s_1 > 0, s_2 > 0, 0 < mu < 1/2): holds"), "{text}");
        assert!(text.contains("Theorem 3 fails"), "{text}");
        let scale = first_scale(&gains, at);
        let factor: f64 =
            scale.split(" with K_P, K_V, K_I ").nth(1).unwrap().split(' ').next().unwrap().parse().unwrap();
        assert!(factor > 100.0 && factor < 1e4, "{scale}");
    }
}
