//! Checks against the thesis's own numbers (Tables 3.2, 3.6, 6.2), the spreadsheet's documented
//! examples, and closed-form simple-regression formulas.

use super::regression::{Line, t_quantile};
use super::settle::{Law, Obs};
use super::*;

fn round_to(x: f64, digits: i32) -> f64 {
    let s = 10f64.powi(digits);
    (x * s).round() / s
}

/// Table 3.6: F* = 1.618642 and p = 0.218255 from SSE(F) = 55617.2091 (df 25) and
/// SSE(R) = 62819.16 (df 27), to the printed digits.
#[test]
fn table_3_6_f_test_from_sums_of_squares() {
    let t = ftest::from_sums(55617.2091, 25.0, 62819.16, 27.0).unwrap();
    // From the printed (rounded) SSE(R) F* = 1.6186426; the printed 1.618642 is within the
    // rounding of SSE(R) = 62819.16 ± 0.005: any SSE(R) in [62819.155, 62819.1597] prints it.
    assert!((t.f - 1.618642).abs() < 1e-6, "F* = {}", t.f);
    assert_eq!(round_to(t.p, 6), 0.218255);
    let lo = ftest::from_sums(55617.2091, 25.0, 62819.157, 27.0).unwrap();
    assert_eq!(round_to(lo.f, 6), 1.618642);
    assert_eq!(round_to(lo.p, 6), 0.218255);
    assert_eq!((t.df_num, t.df_den), (2.0, 25.0));
    // The printed residuals 4881.622 + 50735.59 give SSE(F) to the table's rounding.
    assert!((4881.622 + 50735.59 - 55617.2091_f64).abs() < 0.01);
    assert!(ftest::from_sums(1.0, 25.0, 2.0, 25.0).is_err());
}

/// Simple-regression closed forms (Sxx, Sxy, Syy) for one data set.
fn sse_closed(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxx: f64 = x.iter().map(|v| (v - mx).powi(2)).sum();
    let syy: f64 = y.iter().map(|v| (v - my).powi(2)).sum();
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    syy - sxy * sxy / sxx
}

/// §3.2.3 on raw data (11 "lab" points and 18 "DEM" points at 3 stresses, like Table 3.6's
/// degrees of freedom 9 + 16 and 27): the sums of squares match the closed forms, and F, p follow.
#[test]
fn line_comparison_on_raw_data() {
    let lab_x = [
        103.0, 110.0, 158.0, 160.0, 172.0, 200.0, 241.0, 248.0, 250.0, 300.0, 317.0,
    ];
    let lab_y: Vec<f64> = lab_x
        .iter()
        .enumerate()
        .map(|(i, s)| {
            15.0 + 0.97 * s + [7.0, -5.0, 3.0, -9.0, 4.0, 6.0, -2.0, 8.0, -7.0, 1.0, -4.0][i]
        })
        .collect();
    let mut dem_x = Vec::new();
    let mut dem_y = Vec::new();
    let noise = [12.0, -20.0, 5.0, 18.0, -9.0, -6.0];
    for s in [158.0, 248.0, 317.0] {
        for (k, e) in noise.iter().enumerate() {
            dem_x.push(s);
            dem_y.push(25.0 + 0.9 * s + e + k as f64);
        }
    }
    let c = ftest::compare_lines(
        &[
            (lab_x.to_vec(), lab_y.clone()),
            (dem_x.clone(), dem_y.clone()),
        ],
        true,
    )
    .unwrap();
    assert_eq!(
        (
            c.groups[0].df_residual,
            c.groups[1].df_residual,
            c.combined.df_residual
        ),
        (9, 16, 27)
    );
    assert_eq!(
        (
            c.groups[0].df_total,
            c.groups[1].df_total,
            c.combined.df_total
        ),
        (10, 17, 28)
    );
    let (sl, sd) = (sse_closed(&lab_x, &lab_y), sse_closed(&dem_x, &dem_y));
    assert!((c.groups[0].ss_residual - sl).abs() < 1e-8 * sl);
    assert!((c.groups[1].ss_residual - sd).abs() < 1e-8 * sd);
    let all_x: Vec<f64> = lab_x.iter().chain(&dem_x).copied().collect();
    let all_y: Vec<f64> = lab_y.iter().chain(&dem_y).copied().collect();
    let sr = sse_closed(&all_x, &all_y);
    assert!((c.combined.ss_residual - sr).abs() < 1e-8 * sr);
    // ANOVA identity of each row: regression + residual = total.
    for g in c.groups.iter().chain(std::iter::once(&c.combined)) {
        assert!((g.ss_regression + g.ss_residual - g.ss_total).abs() < 1e-8 * g.ss_total);
    }
    let f = ((sr - sl - sd) / 2.0) / ((sl + sd) / 25.0);
    assert!((c.test.f - f).abs() < 1e-9 * f);
    assert!(c.test.p > 0.0 && c.test.p < 1.0);
}

/// The F upper tail against closed forms: for F(2, d2), P(F > f) = (1 + 2f/d2)^(−d2/2).
#[test]
fn f_tail_matches_closed_form() {
    for (f, d2) in [(1.618642, 25.0), (3.0, 10.0), (0.2, 4.0)] {
        let t = ftest::from_sums(d2, d2, d2 + 2.0 * f, d2 + 2.0).unwrap();
        assert!((t.f - f).abs() < 1e-12);
        let closed = (1.0 + 2.0 * f / d2).powf(-d2 / 2.0);
        assert!((t.p - closed).abs() < 1e-10, "{} vs {closed}", t.p);
    }
}

/// The spreadsheet's documented examples: CONFIDENCE(0.05, 2.5, 50) = 0.692951912 and
/// CONFIDENCE.T(0.05, 1, 50) = 0.284196855; Table 3.4's first column (sd 26.9, n = 3).
#[test]
fn confidence_intervals_match_spreadsheet() {
    assert!((ci::confidence_normal(0.05, 2.5, 50).unwrap() - 0.692951912).abs() < 1e-9);
    assert!((ci::confidence_t(0.05, 1.0, 50).unwrap() - 0.284196855).abs() < 1e-9);
    // n = 3: z = 1.959964, t(0.975, 2) = 4.302653.
    let zn = ci::confidence_normal(0.05, 26.9, 3).unwrap();
    let tn = ci::confidence_t(0.05, 26.9, 3).unwrap();
    assert!((zn - 1.959963985 * 26.9 / 3f64.sqrt()).abs() < 1e-6);
    assert!((tn - 4.302652730 * 26.9 / 3f64.sqrt()).abs() < 1e-6);
    let i = ci::interval(&[50.0, 76.0, 102.0], 0.05).unwrap();
    assert_eq!(i.mean, 76.0);
    assert!((i.sd - 26.0).abs() < 1e-12);
    assert!((i.half_t / i.half_normal - 4.302652730 / 1.959963985).abs() < 1e-8);
    assert!(ci::interval(&[1.0], 0.05).is_err());
}

/// Table 6.2: P = 1,662,042; 2,401,815; 1,454,047; 2,728,421 N and the 45% and 88% improvements.
#[test]
fn table_6_2_buckle_resistance() {
    let p = |s, l| buckle::resistance(8e6, s, l, 0.025).unwrap().p;
    let rows = [
        (1297.0, 16.0, 1_662_042.0),
        (3537.0, 16.0, 2_401_815.0),
        (1297.0, 21.0, 1_454_047.0),
        (3537.0, 21.0, 2_728_421.0),
    ];
    for (s, l, printed) in rows {
        assert_eq!(p(s, l).round(), printed, "S={s} L={l}");
    }
    assert_eq!(
        (100.0 * buckle::improvement(p(1297.0, 16.0), p(3537.0, 16.0))).round(),
        45.0
    );
    assert_eq!(
        (100.0 * buckle::improvement(p(1297.0, 21.0), p(3537.0, 21.0))).round(),
        88.0
    );
    assert!(buckle::resistance(8e6, 1297.0, 0.0, 0.025).is_err());
}

/// Table 3.2: 30,114,276 and 10,656,028 N/m, reproduced by the reconstruction documented in
/// `stiffness`; Eq. 2.23 as written gives different (smaller) values.
#[test]
fn table_3_2_contact_stiffness() {
    let inp = stiffness::Inputs {
        e: 53e9,
        nu: 0.2,
        p: 350.0,
        r: 0.02,
        angle_deg: 15.0,
    };
    let (printed, stated) = stiffness::table_3_2(&inp).unwrap();
    assert_eq!(printed.hertz.secant.round(), 30_114_276.0);
    assert_eq!(printed.cone.secant.round(), 10_656_028.0);
    // As stated: A is 2(1 + ν) = 2.4 times larger, so Hertz stiffness scales by 2.4^(−2/3) and the
    // cone by 2.4^(−1/2) (with the exact angle).
    assert!((stated.a / printed.a - 2.4).abs() < 1e-12);
    let hz = printed.hertz.secant * 2.4f64.powf(-2.0 / 3.0);
    assert!((stated.hertz.secant - hz).abs() < 1e-6 * hz);
    let cone = printed.cone.secant * 2.4f64.powf(-0.5) * (0.26 / 15f64.to_radians()).sqrt();
    assert!((stated.cone.secant - cone).abs() < 1e-6 * cone);
    // Eq. 2.23 for two equal bodies in plane strain is 4(1 − ν²)/E.
    let a = stiffness::compliance(53e9, 0.2, 53e9, 0.2, stiffness::Plane::Strain);
    assert!((a - 4.0 * (1.0 - 0.04) / 53e9).abs() < 1e-25);
}

/// Mohr–Coulomb envelopes: exact data recover c and φ with R² = 1; the slope through the origin
/// is Σxy/Σx²; noisy data match the closed-form R².
#[test]
fn envelope_fits() {
    let s = [103.0, 172.0, 241.0, 158.0, 248.0, 317.0];
    let tau: Vec<f64> = s
        .iter()
        .map(|v| 20.0 + v * 44f64.to_radians().tan())
        .collect();
    let e = envelope::fit(&s, &tau, true).unwrap();
    assert!((e.cohesion - 20.0).abs() < 1e-9 && (e.phi_deg - 44.0).abs() < 1e-9);
    assert!((e.r2 - 1.0).abs() < 1e-12);
    let noisy: Vec<f64> = tau
        .iter()
        .zip([5.0, -3.0, 2.0, -6.0, 4.0, -1.0])
        .map(|(t, d)| t + d)
        .collect();
    let o = envelope::fit(&s, &noisy, false).unwrap();
    let slope = s.iter().zip(&noisy).map(|(a, b)| a * b).sum::<f64>()
        / s.iter().map(|a| a * a).sum::<f64>();
    assert!((o.tan_phi - slope).abs() < 1e-12 && o.cohesion == 0.0);
    let w = envelope::fit(&s, &noisy, true).unwrap();
    let sst: f64 = {
        let m = noisy.iter().sum::<f64>() / 6.0;
        noisy.iter().map(|v| (v - m).powi(2)).sum()
    };
    assert!((w.r2 - (1.0 - sse_closed(&s, &noisy) / sst)).abs() < 1e-12);
    assert!(envelope::fit(&[1.0], &[2.0], true).is_err());
}

/// The matrix prediction interval equals the simple-regression formula
/// t · s · √(1 + 1/n + (x0 − x̄)²/Sxx).
#[test]
fn prediction_interval_matches_simple_regression_formula() {
    let x = [1.0, 2.0, 3.0, 5.0, 8.0, 9.0];
    let y = [2.1, 3.9, 6.2, 9.8, 16.5, 17.7];
    let l = Line::fit(&x, &y).unwrap();
    let (x0, n) = (20.0, 6.0);
    let (yhat, hc, hp) = l.ols.predict(&[1.0, x0], 0.95).unwrap();
    let mx = x.iter().sum::<f64>() / n;
    let sxx: f64 = x.iter().map(|v| (v - mx).powi(2)).sum();
    let s = (sse_closed(&x, &y) / (n - 2.0)).sqrt();
    let t = t_quantile(0.975, 4.0).unwrap();
    assert!((t - 2.776445105).abs() < 1e-8);
    assert!((yhat - (l.intercept + l.slope * x0)).abs() < 1e-12);
    assert!((hp - t * s * (1.0 + 1.0 / n + (x0 - mx).powi(2) / sxx).sqrt()).abs() < 1e-10);
    assert!((hc - t * s * (1.0 / n + (x0 - mx).powi(2) / sxx).sqrt()).abs() < 1e-10);
}

/// Eq. 2.2–2.6: exact data recover the parameters with R² = 1; Eq. 2.3–2.5 are one curve
/// (b₂.₄ = 1 − b₂.₃, b₂.₅ = b₂.₃ − 1) and extrapolate identically, with a prediction interval
/// that widens with the distance beyond the data (678,528 cycles from 1,000).
#[test]
fn settlement_laws() {
    let cycles: Vec<f64> = (1..=20).map(|i| 50.0 * i as f64).collect();
    let power: Vec<Obs> = cycles
        .iter()
        .map(|&n| Obs {
            n,
            eps: 0.002 * n.powf(0.21),
            sigma_d: 0.0,
        })
        .collect();
    let f = settle::fit(Law::Power, &power, 1.0).unwrap();
    assert!(
        (f.a - 0.002).abs() < 1e-12 && (f.b - 0.21).abs() < 1e-12 && (f.r2 - 1.0).abs() < 1e-12
    );
    let sr = settle::fit(Law::StrainRate, &power, 1.0).unwrap();
    let rr = settle::fit(Law::RutRate, &power, 1.0).unwrap();
    assert!((sr.b - 0.79).abs() < 1e-12 && (rr.b + 0.79).abs() < 1e-12);
    let log: Vec<Obs> = cycles
        .iter()
        .map(|&n| Obs {
            n,
            eps: 0.004 + 0.003 * n.log10(),
            sigma_d: 0.0,
        })
        .collect();
    let g = settle::fit(Law::Log, &log, 1.0).unwrap();
    assert!((g.a - 0.004).abs() < 1e-12 && (g.b - 0.003).abs() < 1e-12);
    let mut ul = Vec::new();
    for sd in [100.0, 200.0, 400.0] {
        for &n in &cycles {
            ul.push(Obs {
                n,
                eps: 1e-3 * (sd / 100.0f64).powf(1.3) * n.powf(0.18),
                sigma_d: sd,
            });
        }
    }
    let u = settle::fit(Law::Ullidtz, &ul, 100.0).unwrap();
    assert!(
        (u.a - 1e-3).abs() < 1e-12
            && (u.b - 1.3).abs() < 1e-10
            && (u.c.unwrap() - 0.18).abs() < 1e-10
    );
    assert!(settle::fit(Law::Ullidtz, &power, 100.0).is_err());
    // Noisy power-law data: the three parameterisations predict the same settlement.
    let noisy: Vec<Obs> = power
        .iter()
        .enumerate()
        .map(|(i, o)| Obs {
            eps: o.eps * (1.0 + 0.02 * ((i * 7 % 5) as f64 - 2.0)),
            ..*o
        })
        .collect();
    let pw = settle::fit(Law::Power, &noisy, 1.0).unwrap();
    let srn = settle::fit(Law::StrainRate, &noisy, 1.0).unwrap();
    let target = 678_528.0;
    let a = pw.predict(target, 0.0, 0.95).unwrap();
    let b = srn.predict(target, 0.0, 0.95).unwrap();
    assert!((a.value - b.value).abs() < 1e-9 * a.value && (a.pi.1 - b.pi.1).abs() < 1e-9 * a.pi.1);
    assert!(a.pi.0 < a.ci.0 && a.ci.0 < a.value && a.value < a.ci.1 && a.ci.1 < a.pi.1);
    let near = pw.predict(1000.0, 0.0, 0.95).unwrap();
    assert!((a.pi.1 / a.pi.0) > (near.pi.1 / near.pi.0));
    assert!(Law::parse("power").unwrap() == Law::Power && Law::parse("x").is_err());
}

/// The parallel-lines test from line summaries equals the general linear test on the raw data:
/// the reduced model (each group its intercept, one common slope) fitted directly by least
/// squares, Neter et al. 1974 (the test behind §3.2.3).
#[test]
fn parallel_lines_from_summaries_equal_the_common_slope_fit() {
    let a_x = [158.0, 158.0, 248.0, 248.0, 317.0, 317.0, 317.0];
    let a_y = [170.0, 140.0, 250.0, 231.0, 300.0, 322.0, 315.0];
    let b_x = [150.0, 160.0, 240.0, 250.0, 310.0, 320.0];
    let b_y = [120.0, 165.0, 300.0, 260.0, 380.0, 372.0];
    let sa = ftest::LineSummary::of_points(&a_x, &a_y).unwrap();
    let sb = ftest::LineSummary::of_points(&b_x, &b_y).unwrap();
    let t = ftest::parallel(&[sa.clone(), sb.clone()]).unwrap();
    // The reduced model: columns (group a, group b, x).
    let mut rows = Vec::new();
    let mut y = Vec::new();
    for (x, v) in a_x.iter().zip(&a_y) {
        rows.push(vec![1.0, 0.0, *x]);
        y.push(*v);
    }
    for (x, v) in b_x.iter().zip(&b_y) {
        rows.push(vec![0.0, 1.0, *x]);
        y.push(*v);
    }
    let reduced = regression::Ols::fit(&rows, &y, false).unwrap();
    assert_eq!(reduced.df, 10);
    let sse_full = sa.sse + sb.sse;
    let f = (reduced.sse - sse_full) / (sse_full / 9.0);
    assert!((t.f - f).abs() < 1e-9 * f.max(1.0), "{} vs {f}", t.f);
    assert_eq!((t.df_num, t.df_den), (1.0, 9.0));
    // The same line twice: no difference in slope.
    let same = ftest::parallel(&[sa.clone(), sa]).unwrap();
    assert!(same.f.abs() < 1e-12 && (same.p - 1.0).abs() < 1e-12);
    assert!(ftest::parallel(&[sb]).is_err());
}

/// Table 3.6 and §3.2.1: the laboratory line (11 tests, φ = 44°, SSR 60664.4, SSE 4881.622)
/// and the thesis DEM line (18 runs, 6 at each of 158, 248, 317 kPa, SSR 79548.19, SSE
/// 50735.59) as summaries. The DEM's R² and slope follow from its sums alone; the two-group
/// test of equal slopes in its closed form, (b₁ − b₂)² / (s² (1/Sxx₁ + 1/Sxx₂)).
#[test]
fn lab_and_thesis_dem_envelopes_from_table_3_6() {
    use shear_validation::*;
    let lab = lab_line();
    let dem = thesis_dem_line();
    assert_eq!((lab.n, dem.n), (11, 18));
    // 6 × (83² + 7² + 76²) kPa² about the mean 241 kPa.
    assert!((dem.sxx - 76284.0).abs() < 1e-9);
    assert!((DEM_SS_REGRESSION / DEM_SS_TOTAL - 0.6106).abs() < 1e-4);
    let dem_phi = dem.slope.atan().to_degrees();
    assert!((dem_phi - 45.60).abs() < 0.01, "{dem_phi}");
    assert!((lab.sxx - 60664.4 / 44f64.to_radians().tan().powi(2)).abs() < 1e-9);
    let s2 = (LAB_SS_RESIDUAL + DEM_SS_RESIDUAL) / 25.0;
    let f = (lab.slope - dem.slope).powi(2) / (s2 * (1.0 / lab.sxx + 1.0 / dem.sxx));
    let t = ftest::parallel(&[lab, dem]).unwrap();
    assert!((t.f - f).abs() < 1e-9, "{} vs {f}", t.f);
    assert!(t.f < 0.1 && t.p > 0.8, "{t:?}");
}

/// Runs are grouped by plate stress (within 5%), each group's mean and t interval are its own
/// runs', and a set at one stress only is refused.
#[test]
fn shear_runs_grouped_by_normal_stress() {
    use shear_validation::*;
    let run = |s: f64, tau: f64, share: Option<f64>| RunPeak {
        name: format!("{s}-{tau}"),
        sigma_plate: s,
        sigma_total: s + 50.0,
        tau,
        at_mm: 3.0,
        travel_mm: 25.0,
        peak_found: true,
        uplift: 50.0,
        share,
    };
    let runs = [
        run(158.2, 150.0, Some(0.2)),
        run(317.0, 300.0, None),
        run(157.9, 170.0, Some(0.4)),
        run(248.1, 240.0, None),
        run(248.0, 260.0, None),
    ];
    let v = validate(&runs).unwrap();
    assert_eq!(v.groups.len(), 3);
    let g = &v.groups[0];
    assert_eq!((g.n, g.tau_mean, g.share_max), (2, 160.0, Some(0.4)));
    // t(0.975, 1) = 12.706: 12.706 × 14.142 / √2.
    assert!((g.tau_half_width.unwrap() - 127.062).abs() < 0.01);
    assert_eq!(v.groups[2].tau_half_width, None);
    let (lo, hi) = v.plate.phi_interval_deg;
    assert!(lo < v.plate.with_cohesion.phi_deg && v.plate.with_cohesion.phi_deg < hi);
    assert!((g.ratio_total - (150.0 / 208.2 + 170.0 / 207.9) / 2.0).abs() < 1e-12);
    assert!(validate(&runs[..1]).is_err());
    assert!(validate(&[runs[0].clone(), runs[2].clone(), runs[0].clone()]).is_err());
}
