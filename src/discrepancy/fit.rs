//! The numerical steps of the analysis as pure functions (docs/discrepancy.md, "Method"):
//! surrogates of a response over a candidate's parameters, the bounded search, the profile
//! interval, and the significance tests. They know nothing of decks or runs.

use statrs::distribution::{ChiSquared, ContinuousCDF, FisherSnedecor, StudentsT};

/// A parameter axis of a search: bounds and whether the search runs in log scale.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
    /// Search in ln(value) (for positive scale-like parameters).
    pub log: bool,
}

impl Axis {
    /// The value at `u` ∈ [0, 1] along the axis.
    pub fn at(&self, u: f64) -> f64 {
        let u = u.clamp(0.0, 1.0);
        if self.log {
            (self.lo.ln() + u * (self.hi.ln() - self.lo.ln())).exp()
        } else {
            self.lo + u * (self.hi - self.lo)
        }
    }
    /// The position `u` ∈ [0, 1] of `v` (clamped).
    pub fn unit(&self, v: f64) -> f64 {
        let u = if self.log {
            (v.ln() - self.lo.ln()) / (self.hi.ln() - self.lo.ln())
        } else {
            (v - self.lo) / (self.hi - self.lo)
        };
        if u.is_finite() {
            u.clamp(0.0, 1.0)
        } else {
            0.0
        }
    }
    /// `n` values evenly spaced (in the axis's scale) from lo to hi.
    pub fn grid(&self, n: usize) -> Vec<f64> {
        if n <= 1 {
            return vec![self.at(0.5)];
        }
        (0..n).map(|i| self.at(i as f64 / (n - 1) as f64)).collect()
    }
}

/// Monotone piecewise-cubic Hermite interpolation (Fritsch & Carlson 1980) through points
/// sorted by x; constant beyond the ends. It never overshoots the data, so a surrogate built
/// from a few DEM runs has no minimum the runs do not show.
#[derive(Clone, Debug)]
pub struct Pchip {
    x: Vec<f64>,
    y: Vec<f64>,
    d: Vec<f64>,
}

impl Pchip {
    /// The interpolant of `(x, y)` pairs (any order; equal x are averaged).
    pub fn new(points: &[(f64, f64)]) -> Pchip {
        let mut p: Vec<(f64, f64)> = points.to_vec();
        p.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut x: Vec<f64> = Vec::new();
        let mut y: Vec<f64> = Vec::new();
        let mut count: Vec<f64> = Vec::new();
        for (xi, yi) in p {
            if let Some(&last) = x.last()
                && (xi - last).abs() <= 1e-12 * (1.0 + last.abs())
            {
                let k = y.len() - 1;
                y[k] = (y[k] * count[k] + yi) / (count[k] + 1.0);
                count[k] += 1.0;
                continue;
            }
            x.push(xi);
            y.push(yi);
            count.push(1.0);
        }
        let n = x.len();
        let mut d = vec![0.0; n];
        if n >= 2 {
            let h: Vec<f64> = (0..n - 1).map(|i| x[i + 1] - x[i]).collect();
            let s: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / h[i]).collect();
            if n == 2 {
                d[0] = s[0];
                d[1] = s[0];
            } else {
                for i in 1..n - 1 {
                    if s[i - 1] * s[i] <= 0.0 {
                        d[i] = 0.0;
                    } else {
                        let w1 = 2.0 * h[i] + h[i - 1];
                        let w2 = h[i] + 2.0 * h[i - 1];
                        d[i] = (w1 + w2) / (w1 / s[i - 1] + w2 / s[i]);
                    }
                }
                d[0] = end_slope(h[0], h[1], s[0], s[1]);
                d[n - 1] = end_slope(h[n - 2], h[n - 3], s[n - 2], s[n - 3]);
            }
        }
        Pchip { x, y, d }
    }

    /// The interpolated value at `t`.
    pub fn eval(&self, t: f64) -> f64 {
        let n = self.x.len();
        if n == 0 {
            return f64::NAN;
        }
        if n == 1 || t <= self.x[0] {
            return self.y[0];
        }
        if t >= self.x[n - 1] {
            return self.y[n - 1];
        }
        let i = match self.x.binary_search_by(|v| v.total_cmp(&t)) {
            Ok(i) => return self.y[i],
            Err(i) => i - 1,
        };
        let h = self.x[i + 1] - self.x[i];
        let s = (t - self.x[i]) / h;
        let (h00, h10, h01, h11) = (
            (1.0 + 2.0 * s) * (1.0 - s) * (1.0 - s),
            s * (1.0 - s) * (1.0 - s),
            s * s * (3.0 - 2.0 * s),
            s * s * (s - 1.0),
        );
        h00 * self.y[i] + h10 * h * self.d[i] + h01 * self.y[i + 1] + h11 * h * self.d[i + 1]
    }
}

/// The three-point end slope of Fritsch–Carlson, kept monotone.
fn end_slope(h0: f64, h1: f64, s0: f64, s1: f64) -> f64 {
    let d = ((2.0 * h0 + h1) * s0 - h0 * s1) / (h0 + h1);
    if d * s0 <= 0.0 {
        0.0
    } else if s0 * s1 <= 0.0 && d.abs() > 3.0 * s0.abs() {
        3.0 * s0
    } else {
        d
    }
}

/// A thin-plate spline through scattered points of the unit square (with its linear part), the
/// surrogate of a two-parameter candidate. Exact at the points.
#[derive(Clone, Debug)]
pub struct ThinPlate {
    centres: Vec<[f64; 2]>,
    w: Vec<f64>,
    lin: [f64; 3],
}

fn tps_kernel(r2: f64) -> f64 {
    if r2 <= 0.0 { 0.0 } else { 0.5 * r2 * r2.ln() }
}

impl ThinPlate {
    /// The spline through `(point, value)` (points in [0,1]²; duplicates averaged). `None` when
    /// the points do not span the plane (fewer than three not on one line).
    pub fn new(points: &[([f64; 2], f64)]) -> Option<ThinPlate> {
        let mut c: Vec<[f64; 2]> = Vec::new();
        let mut v: Vec<f64> = Vec::new();
        let mut cnt: Vec<f64> = Vec::new();
        for (p, y) in points {
            if let Some(k) = c
                .iter()
                .position(|q| (q[0] - p[0]).abs() < 1e-9 && (q[1] - p[1]).abs() < 1e-9)
            {
                v[k] = (v[k] * cnt[k] + y) / (cnt[k] + 1.0);
                cnt[k] += 1.0;
            } else {
                c.push(*p);
                v.push(*y);
                cnt.push(1.0);
            }
        }
        let n = c.len();
        if n < 3 {
            return None;
        }
        let m = n + 3;
        let mut a = nalgebra::DMatrix::<f64>::zeros(m, m);
        let mut b = nalgebra::DVector::<f64>::zeros(m);
        for i in 0..n {
            for j in 0..n {
                let r2 = (c[i][0] - c[j][0]).powi(2) + (c[i][1] - c[j][1]).powi(2);
                a[(i, j)] = tps_kernel(r2);
            }
            let row = [1.0, c[i][0], c[i][1]];
            for (k, &r) in row.iter().enumerate() {
                a[(i, n + k)] = r;
                a[(n + k, i)] = r;
            }
            b[i] = v[i];
        }
        let sol = a.lu().solve(&b)?;
        if sol.iter().any(|x| !x.is_finite()) {
            return None;
        }
        Some(ThinPlate {
            centres: c,
            w: sol.rows(0, n).iter().copied().collect(),
            lin: [sol[n], sol[n + 1], sol[n + 2]],
        })
    }

    /// The value at `p` (clamped to the unit square).
    pub fn eval(&self, p: [f64; 2]) -> f64 {
        let p = [p[0].clamp(0.0, 1.0), p[1].clamp(0.0, 1.0)];
        let mut s = self.lin[0] + self.lin[1] * p[0] + self.lin[2] * p[1];
        for (c, w) in self.centres.iter().zip(&self.w) {
            s += w * tps_kernel((c[0] - p[0]).powi(2) + (c[1] - p[1]).powi(2));
        }
        s
    }
}

/// A surrogate of one condition's response over a candidate's parameters (in unit coordinates
/// of its axes).
#[derive(Clone, Debug)]
pub enum Surrogate {
    /// One parameter.
    One(Pchip),
    /// Two parameters.
    Two(ThinPlate),
}

impl Surrogate {
    /// Built from runs at unit coordinates `u` (length 1 or 2) with response `y`.
    pub fn new(points: &[(Vec<f64>, f64)]) -> Option<Surrogate> {
        let dim = points.first()?.0.len();
        match dim {
            1 => Some(Surrogate::One(Pchip::new(
                &points.iter().map(|(u, y)| (u[0], *y)).collect::<Vec<_>>(),
            ))),
            2 => ThinPlate::new(
                &points
                    .iter()
                    .map(|(u, y)| ([u[0], u[1]], *y))
                    .collect::<Vec<_>>(),
            )
            .map(Surrogate::Two),
            _ => None,
        }
    }
    /// The value at unit coordinates `u`.
    pub fn eval(&self, u: &[f64]) -> f64 {
        match self {
            Surrogate::One(p) => p.eval(u[0]),
            Surrogate::Two(t) => t.eval([u[0], u.get(1).copied().unwrap_or(0.5)]),
        }
    }
}

/// The bounded minimum of `f` over the unit cube of dimension `dim` (1 or 2): a dense grid,
/// then a shrinking pattern search around its best point. Deterministic.
pub fn minimise(dim: usize, f: &dyn Fn(&[f64]) -> f64) -> (Vec<f64>, f64) {
    let n = if dim == 1 { 401 } else { 61 };
    let mut best = (vec![0.5; dim], f64::INFINITY);
    let consider = |u: Vec<f64>, best: &mut (Vec<f64>, f64)| {
        let v = f(&u);
        if v < best.1 {
            *best = (u, v);
        }
    };
    if dim == 1 {
        for i in 0..n {
            consider(vec![i as f64 / (n - 1) as f64], &mut best);
        }
    } else {
        for i in 0..n {
            for j in 0..n {
                consider(
                    vec![i as f64 / (n - 1) as f64, j as f64 / (n - 1) as f64],
                    &mut best,
                );
            }
        }
    }
    let mut step = 1.0 / (n - 1) as f64;
    while step > 1e-7 {
        let mut moved = false;
        for k in 0..dim {
            for s in [-step, step] {
                let mut u = best.0.clone();
                u[k] = (u[k] + s).clamp(0.0, 1.0);
                let v = f(&u);
                if v < best.1 {
                    best = (u, v);
                    moved = true;
                }
            }
        }
        if !moved {
            step *= 0.5;
        }
    }
    best
}

/// A measured condition's mean and the variances that make its residual uncertain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Target {
    /// Mean measured value.
    pub measured: f64,
    /// Variance of that mean (measurement), if known.
    pub measured_var: Option<f64>,
}

/// The weight of a residual: 1 / (measurement variance + prediction variance), or 1 when the
/// measurement variance is unknown (then the fit is ordinary least squares).
pub fn weight(t: &Target, pred_var: f64) -> f64 {
    match t.measured_var {
        Some(v) if v + pred_var > 0.0 => 1.0 / (v + pred_var),
        _ => 1.0,
    }
}

/// Σ w (measured − predicted)² over the given conditions.
pub fn weighted_sse(targets: &[Target], preds: &[f64], pred_var: &[f64], rows: &[usize]) -> f64 {
    rows.iter()
        .map(|&i| weight(&targets[i], pred_var[i]) * (targets[i].measured - preds[i]).powi(2))
        .sum()
}

/// Root-mean-square of `measured − predicted` over `rows`.
pub fn rmse(targets: &[Target], preds: &[f64], rows: &[usize]) -> f64 {
    if rows.is_empty() {
        return f64::NAN;
    }
    (rows
        .iter()
        .map(|&i| (targets[i].measured - preds[i]).powi(2))
        .sum::<f64>()
        / rows.len() as f64)
        .sqrt()
}

/// Upper tail of χ²(df) at `x`.
pub fn chi2_p(x: f64, df: f64) -> f64 {
    match ChiSquared::new(df) {
        Ok(d) if x.is_finite() => 1.0 - d.cdf(x.max(0.0)),
        _ => f64::NAN,
    }
}

/// Upper tail of F(d1, d2) at `x`.
pub fn f_p(x: f64, d1: f64, d2: f64) -> f64 {
    match FisherSnedecor::new(d1, d2) {
        Ok(d) if x.is_finite() => 1.0 - d.cdf(x.max(0.0)),
        _ => f64::NAN,
    }
}

/// Two-sided p of a Student t statistic.
pub fn t_p(t: f64, df: f64) -> f64 {
    match StudentsT::new(0.0, 1.0, df) {
        Ok(d) if t.is_finite() => 2.0 * (1.0 - d.cdf(t.abs())),
        _ => f64::NAN,
    }
}

/// The (1−α) quantile of χ²(df).
pub fn chi2_quantile(q: f64, df: f64) -> f64 {
    ChiSquared::new(df).map_or(f64::NAN, |d| d.inverse_cdf(q))
}

/// The q quantile of F(d1, d2).
pub fn f_quantile(q: f64, d1: f64, d2: f64) -> f64 {
    FisherSnedecor::new(d1, d2).map_or(f64::NAN, |d| d.inverse_cdf(q))
}

/// The result of a significance test.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Test {
    /// What was tested.
    pub name: String,
    /// The statistic.
    pub statistic: f64,
    /// Its p-value.
    pub p_value: f64,
    /// How it was computed (χ², t, F and degrees of freedom).
    pub method: String,
}

/// Are the residuals `r_i` (with known variances `var_i`, or unknown) consistent with zero?
/// Known: χ² = Σ r²/var on n degrees of freedom. Unknown: the one-sample t test of the mean
/// residual (n − 1 degrees of freedom), which sees a bias but not a trend.
pub fn residual_test(r: &[f64], var: Option<&[f64]>) -> Test {
    let n = r.len() as f64;
    match var {
        Some(v) => {
            let x: f64 = r.iter().zip(v).map(|(r, v)| r * r / v).sum();
            Test {
                name: "residuals = 0".into(),
                statistic: x,
                p_value: chi2_p(x, n),
                method: format!("chi-squared, {n} df (measurement and replicate variances)"),
            }
        }
        None => {
            let mean = r.iter().sum::<f64>() / n;
            let sd = (r.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
            let t = mean / (sd / n.sqrt());
            Test {
                name: "mean residual = 0".into(),
                statistic: t,
                p_value: if n >= 2.0 { t_p(t, n - 1.0) } else { f64::NAN },
                method: format!(
                    "one-sample t, {} df (no measurement variance given)",
                    n - 1.0
                ),
            }
        }
    }
}

/// Trend of residuals `r` against a condition variable `x`: the slope's t test (weighted least
/// squares with weights `w`) and, with four or more distinct x, the curvature's (a quadratic
/// term), each with its p-value.
pub fn trend_tests(var: &str, x: &[f64], r: &[f64], w: &[f64]) -> Vec<Test> {
    let mut out = Vec::new();
    let distinct = {
        let mut v: Vec<f64> = x.to_vec();
        v.sort_by(f64::total_cmp);
        v.dedup();
        v.len()
    };
    for (degree, label) in [(1usize, "slope"), (2, "curvature")] {
        if distinct < degree + 2 {
            continue;
        }
        if let Some((coef, se, df)) = wls_poly(x, r, w, degree) {
            let t = coef / se;
            out.push(Test {
                name: format!("residual {label} against {var}"),
                statistic: t,
                p_value: t_p(t, df),
                method: format!("t of the degree-{degree} coefficient, {df} df"),
            });
        }
    }
    out
}

/// Weighted least-squares polynomial fit of degree `d`: the top coefficient, its standard
/// error (from the residual scatter) and the residual degrees of freedom.
fn wls_poly(x: &[f64], y: &[f64], w: &[f64], d: usize) -> Option<(f64, f64, f64)> {
    let n = x.len();
    let p = d + 1;
    if n <= p {
        return None;
    }
    let mean = x.iter().sum::<f64>() / n as f64;
    let scale = x
        .iter()
        .map(|v| (v - mean).abs())
        .fold(0.0, f64::max)
        .max(1e-300);
    let mut a = nalgebra::DMatrix::<f64>::zeros(n, p);
    let mut b = nalgebra::DVector::<f64>::zeros(n);
    for i in 0..n {
        let s = w[i].sqrt();
        let t = (x[i] - mean) / scale;
        for k in 0..p {
            a[(i, k)] = s * t.powi(k as i32);
        }
        b[i] = s * y[i];
    }
    let ata = a.transpose() * &a;
    let inv = ata.clone().try_inverse()?;
    let coef = &inv * a.transpose() * &b;
    let res = &b - &a * &coef;
    let df = (n - p) as f64;
    let s2 = res.norm_squared() / df;
    let se = (s2 * inv[(d, d)]).sqrt();
    if !se.is_finite() || se <= 0.0 {
        return None;
    }
    Some((coef[d], se, df))
}

/// Is a fit with `k` parameters significantly better than the baseline? Known variances: the
/// likelihood-ratio test Δχ² = SSE₀ − SSE₁ against χ²(k). Unknown: the extra-sum-of-squares F
/// test F = ((SSE₀ − SSE₁)/k) / (SSE₁/(n − k)).
pub fn improvement_test(sse0: f64, sse1: f64, n: usize, k: usize, known_var: bool) -> Test {
    if known_var {
        let x = sse0 - sse1;
        Test {
            name: "fit better than the baseline".into(),
            statistic: x,
            p_value: chi2_p(x, k as f64),
            method: format!("likelihood ratio, chi-squared {k} df"),
        }
    } else {
        let df2 = n as f64 - k as f64;
        let f = ((sse0 - sse1) / k as f64) / (sse1 / df2).max(1e-300);
        Test {
            name: "fit better than the baseline".into(),
            statistic: f,
            p_value: if df2 > 0.0 {
                f_p(f, k as f64, df2)
            } else {
                f64::NAN
            },
            method: format!("extra sum of squares F, ({k}, {df2}) df"),
        }
    }
}

/// The largest box of grid indices (`sizes` points per axis, one or two axes) whose every
/// point is `good`, at least `min` points along each axis: (low, high) corner indices, or None.
/// Ties go to the box nearest the grid's low corner (the first found).
pub fn largest_box(
    sizes: &[usize],
    min: usize,
    good: &dyn Fn(&[usize]) -> bool,
) -> Option<(Vec<usize>, Vec<usize>)> {
    let ranges = |n: usize| -> Vec<(usize, usize)> {
        (0..n)
            .flat_map(|a| (a..n).map(move |b| (a, b)))
            .filter(|(a, b)| b - a + 1 >= min)
            .collect()
    };
    let mut best: Option<(usize, Vec<usize>, Vec<usize>)> = None;
    let mut consider = |lo: Vec<usize>, hi: Vec<usize>| {
        let count: usize = lo.iter().zip(&hi).map(|(a, b)| b - a + 1).product();
        if best.as_ref().is_some_and(|b| b.0 >= count) {
            return;
        }
        let all = if lo.len() == 1 {
            (lo[0]..=hi[0]).all(|i| good(&[i]))
        } else {
            (lo[0]..=hi[0]).all(|i| (lo[1]..=hi[1]).all(|j| good(&[i, j])))
        };
        if all {
            best = Some((count, lo, hi));
        }
    };
    if sizes.len() == 1 {
        for (a, b) in ranges(sizes[0]) {
            consider(vec![a], vec![b]);
        }
    } else {
        for (a, b) in ranges(sizes[0]) {
            for (c, d) in ranges(sizes[1]) {
                consider(vec![a, c], vec![b, d]);
            }
        }
    }
    best.map(|(_, lo, hi)| (lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pchip_is_exact_at_nodes_monotone_and_reproduces_lines() {
        let p = Pchip::new(&[(0.0, 0.0), (1.0, 1.0), (2.0, 4.0), (3.0, 9.0), (4.0, 9.0)]);
        for (x, y) in [(0.0, 0.0), (1.0, 1.0), (2.0, 4.0), (3.0, 9.0)] {
            assert_eq!(p.eval(x), y);
        }
        // No overshoot on the flat end: between 3 and 4 the value stays at 9.
        for i in 0..=10 {
            let v = p.eval(3.0 + i as f64 / 10.0);
            assert!((v - 9.0).abs() < 1e-12, "{v}");
        }
        let l = Pchip::new(&[(0.0, 1.0), (0.5, 2.0), (2.0, 5.0)]);
        assert!((l.eval(1.3) - 3.6).abs() < 1e-12);
        assert_eq!(l.eval(-1.0), 1.0);
        assert_eq!(l.eval(9.0), 5.0);
    }

    #[test]
    fn thin_plate_is_exact_at_points_and_reproduces_planes() {
        let mut pts = Vec::new();
        for i in 0..4 {
            for j in 0..3 {
                let (u, v) = (i as f64 / 3.0, j as f64 / 2.0);
                pts.push(([u, v], 2.0 + 3.0 * u - v));
            }
        }
        let t = ThinPlate::new(&pts).unwrap();
        for (p, y) in &pts {
            assert!((t.eval(*p) - y).abs() < 1e-9);
        }
        assert!((t.eval([0.37, 0.81]) - (2.0 + 3.0 * 0.37 - 0.81)).abs() < 1e-9);
    }

    #[test]
    fn minimise_finds_interior_and_boundary_minima() {
        let (u, v) = minimise(1, &|u| (u[0] - 0.3141).powi(2));
        assert!((u[0] - 0.3141).abs() < 1e-6 && v < 1e-12);
        let (u, _) = minimise(1, &|u| u[0]);
        assert_eq!(u[0], 0.0);
        let (u, _) = minimise(2, &|u| (u[0] - 0.7).powi(2) + 2.0 * (u[1] - 0.2).powi(2));
        assert!((u[0] - 0.7).abs() < 1e-6 && (u[1] - 0.2).abs() < 1e-6);
    }

    #[test]
    fn axes_map_log_and_linear() {
        let a = Axis {
            lo: 0.1,
            hi: 10.0,
            log: true,
        };
        assert!((a.at(0.5) - 1.0).abs() < 1e-12);
        assert!((a.unit(1.0) - 0.5).abs() < 1e-12);
        let g = a.grid(3);
        assert!((g[0] - 0.1).abs() < 1e-12 && (g[2] - 10.0).abs() < 1e-9);
        let b = Axis {
            lo: 1.0,
            hi: 3.0,
            log: false,
        };
        assert_eq!(b.at(0.25), 1.5);
    }

    /// Textbook values: χ²(2) upper tail at 5.991 is 0.05; F(1, 10) at 4.965 is 0.05; t(10)
    /// two-sided at 2.228 is 0.05.
    #[test]
    fn tails_match_tables() {
        assert!((chi2_p(5.991, 2.0) - 0.05).abs() < 1e-3);
        assert!((f_p(4.965, 1.0, 10.0) - 0.05).abs() < 1e-3);
        assert!((t_p(2.228, 10.0) - 0.05).abs() < 1e-3);
        assert!((chi2_quantile(0.95, 1.0) - 3.841).abs() < 1e-3);
    }

    #[test]
    fn trend_test_sees_a_slope_and_not_noise() {
        let x: Vec<f64> = (0..8).map(|i| i as f64).collect();
        let noise = [0.1, -0.2, 0.15, -0.05, 0.2, -0.1, -0.15, 0.05];
        let r: Vec<f64> = x.iter().zip(&noise).map(|(x, n)| 0.5 * x + n).collect();
        let w = vec![1.0; 8];
        let t = trend_tests("x", &x, &r, &w);
        assert!(t[0].p_value < 1e-6, "{t:?}");
        let t = trend_tests("x", &x, &noise, &w);
        assert!(t[0].p_value > 0.05, "{t:?}");
    }

    #[test]
    fn the_largest_good_box_leaves_out_the_failed_grid_points() {
        // 1-D: runs fail at the two highest of seven points.
        let b = largest_box(&[7], 3, &|i: &[usize]| i[0] < 5);
        assert_eq!(b, Some((vec![0], vec![4])));
        // Fewer than three good points in a row: none.
        assert_eq!(
            largest_box(&[5], 3, &|i: &[usize]| i[0].is_multiple_of(2)),
            None
        );
        // 2-D 6 × 4: a failed corner (5, 3) leaves the 5 × 4 box or the 6 × 3 box; 5 × 4 = 20
        // points beat 6 × 3 = 18.
        let b = largest_box(&[6, 4], 3, &|i: &[usize]| !(i[0] == 5 && i[1] == 3));
        assert_eq!(b, Some((vec![0, 0], vec![4, 3])));
    }
}
