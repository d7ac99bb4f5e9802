//! Breakable stones (BRKG, issue 16 point 1; docs/mechanisms.md "BRKG") through the engine's
//! real breakage code path (`World::step` → breakage phase → `World::split_stone`). Each test
//! names the formula it checks.

use bloks3d::engine::breakage::StoneLoad;
use bloks3d::engine::mech::{Breakage, strength_variate};
use bloks3d::engine::plane::{PlaneBc, PlaneMotionKind};
use bloks3d::engine::scenario::{PileSpec, dropped_pile};
use bloks3d::engine::{BlockSpec, ContactSpec, InitParams, MaterialSpec, World};
use bloks3d::geom::{Polyhedron, Vec3};
use nalgebra::UnitQuaternion;

const RHO: f64 = 2600.0;
const C: f64 = 100.0;

/// Material 0 (stones) and 1 (platens), kn = 10⁸ N/m per point, global damping `gldgrt`.
fn world(g: f64, gldgrt: f64) -> World {
    let init = InitParams {
        gravity: Vec3::new(0.0, 0.0, -g),
        esizmn: 1.0,
        esizmx: 1.0,
        bsizmn: 1.0,
        bsizav: 1.0,
        ctdgrt: 0.1,
        gldgrt,
        frac: 0.1,
        power2: 1.0,
        cells: [20, 20, 20],
        bsize: 10.0,
    };
    let m = MaterialSpec::new(1e9, 0.25, RHO * g);
    let c = ContactSpec::new(1e8, 5e7, 0.5);
    World::new(init, &[m, m], &[c, c, c]).expect("world")
}

fn cube_at(w: &mut World, at: Vec3, rotation: UnitQuaternion<f64>) -> usize {
    w.add_block(BlockSpec {
        shape: Polyhedron::cuboid(1.0, 1.0, 1.0).expect("cube"),
        position: at,
        rotation,
        material: 0,
        fixed: false,
        prototype: None,
    })
    .expect("block")
}

/// Floor z = C and a top platen at z = C + 1 + gap moving down at `speed` (plane BC).
fn platens(w: &mut World, gap: f64, speed: f64) {
    w.add_plane(1, Vec3::new(C, C, C), Vec3::z(), vec![])
        .expect("floor");
    let bc = PlaneBc {
        direction: -Vec3::z(),
        kind: PlaneMotionKind::Constant { speed },
        nsteps: 1_000_000,
    };
    w.add_plane(1, Vec3::new(C, C, C + 1.0 + gap), Vec3::z(), vec![bc])
        .expect("platen");
}

/// The largest pair normal force Fns on block `i` this cycle (the criterion's F).
fn load_on(w: &World, i: usize) -> f64 {
    w.contacts()
        .filter(|c| c.a == i || c.b == bloks3d::engine::body::Other::Block(i as u32))
        .map(|c| c.normal_sum)
        .fold(0.0, f64::max)
}

const BRK: Breakage = Breakage {
    sigma0: 1e6,
    d0: 1.0,
    m: 5.0,
    dmin: 0.1,
};

/// A unit cube between a floor and a descending platen (force rising ~0.15% of the strength per
/// cycle) splits at the first cycle its σ = F/d² (d = (6V/π)^(1/3); McDowell & Bolton 1998)
/// exceeds its drawn strength σ_s = σ₀(d)(−ln u)^(1/m), σ₀(d) = σ₀(d/d₀)^(−3/m): σ at the
/// break within 2% of σ_s, and σ ≤ σ_s at every cycle before.
#[test]
fn stone_between_platens_breaks_at_its_drawn_strength_and_not_before() {
    let mut w = world(9.81, 0.3);
    let i = cube_at(&mut w, Vec3::new(C, C, C + 0.5), UnitQuaternion::identity());
    platens(&mut w, 1e-3, 0.01);
    w.set_breakage(0, BRK, 7).expect("brkg");
    let d = w.blocks()[i].size();
    let sigma_s = w.stone_strength(i).expect("breakable");
    // The draw is the formula with the stone's own variate.
    let want =
        BRK.sigma0 * (d / BRK.d0).powf(-3.0 / BRK.m) * (-strength_variate(7, i).ln()).powf(0.2);
    assert_eq!(sigma_s, want);
    w.begin_run();
    let mut before = 0.0f64;
    let mut at_break = None;
    for _ in 0..20_000 {
        w.step().expect("step");
        let sigma = load_on(&w, i) / (d * d);
        if !w.blocks()[i].alive {
            at_break = Some(sigma);
            break;
        }
        assert!(sigma <= sigma_s, "{sigma} > {sigma_s} without a break");
        before = before.max(sigma);
    }
    let s = at_break.expect("the stone breaks");
    assert!(
        s > sigma_s && s <= 1.02 * sigma_s,
        "σ = {s}, σ_s = {sigma_s}"
    );
    assert!(
        before >= 0.98 * sigma_s,
        "loaded up to {before} of {sigma_s}"
    );
    let st = w.break_state();
    assert_eq!(st.breaks, 1);
    assert!((st.broken_mass - RHO).abs() < 1e-9 * RHO);
    // Two halves (the cut contains the vertical force line through the centroid), both kept.
    let frags: Vec<usize> = w.live_blocks().collect();
    assert_eq!(frags.len(), 2);
    for &f in &frags {
        assert!((w.blocks()[f].volume - 0.5).abs() < 1e-12);
        assert!(st.is_fragment(f));
    }
    // The per-point law's artefact (docs/mechanisms.md, "Fragments arm before they break"): at
    // the next cycle each half carries about the parent's whole F (the cut adds points to both
    // contact faces); a half stays fresh (does not break on it) unless σ = F/d_f² was within its
    // own strength, which arms it.
    w.step().expect("step");
    for &f in &frags {
        let ratio = load_on(&w, f) / (s * d * d);
        assert!(
            (0.9..1.1).contains(&ratio),
            "fragment {f}: F/F_parent = {ratio}"
        );
        let df = w.blocks()[f].size();
        let sf = w.stone_strength(f).expect("fragment strength");
        assert_eq!(w.break_state().is_fresh(f), load_on(&w, f) / (df * df) > sf);
        assert!(w.blocks()[f].alive);
    }
    assert_eq!(w.break_state().breaks, 1);
    // The run goes on with the fragments in contact.
    w.run(50, |_| true).expect("run");
    assert!(w.contact_count() >= 2);
}

/// Conservation at a split (the parent's velocity field v + ω × r given to each fragment, with
/// ω): Σm_i = m, Σm_i v_i = m v, Σ(I_i ω + m_i c_i × v_i) = I ω + m c × v (parallel-axis
/// theorem), all to round-off, and the kinetic energy ½Σ(m_i v_i² + ωᵀI_iω) not above the
/// parent's; both fragments convex and tiling the parent (ΣV_i = V).
#[test]
fn a_split_conserves_mass_momentum_and_angular_momentum() {
    let mut w = world(9.81, 0.0);
    let rot = UnitQuaternion::from_euler_angles(0.3, -0.7, 1.1);
    let i = cube_at(&mut w, Vec3::new(C, C, C), rot);
    w.set_breakage(0, Breakage { dmin: 0.0, ..BRK }, 1)
        .expect("brkg");
    let (v, om) = (Vec3::new(0.4, -1.3, 2.2), Vec3::new(3.0, 0.5, -1.7));
    w.set_block_motion(i, v, om);
    let p = w.blocks()[i].clone();
    let l_of = |b: &bloks3d::engine::body::Block| {
        b.angular_momentum() + b.position.cross(&(b.velocity * b.mass))
    };
    let (m0, p0, l0, ke0) = (p.mass, p.velocity * p.mass, l_of(&p), p.kinetic_energy());
    // An off-centre oblique load: the cut contains its line and the centroid.
    let load = StoneLoad {
        force: 1.0,
        point: p.position + Vec3::new(0.21, -0.13, 0.35),
        normal: Vec3::new(0.2, 0.1, 1.0).normalize(),
    };
    let rep = w.split_stone(i, &load).expect("split");
    assert_eq!(rep.fragments.len(), 2);
    assert!(!w.blocks()[i].alive);
    let fr: Vec<_> = rep
        .fragments
        .iter()
        .map(|&j| w.blocks()[j].clone())
        .collect();
    let m: f64 = fr.iter().map(|b| b.mass).sum();
    let vol: f64 = fr.iter().map(|b| b.volume).sum();
    let mom: Vec3 = fr.iter().map(|b| b.velocity * b.mass).sum();
    let l: Vec3 = fr.iter().map(l_of).sum();
    let ke: f64 = fr.iter().map(|b| b.kinetic_energy()).sum();
    assert!((m - m0).abs() <= 1e-13 * m0, "{m} {m0}");
    assert!((vol - 1.0).abs() <= 1e-13, "{vol}");
    assert!((mom - p0).norm() <= 1e-12 * p0.norm(), "{mom} {p0}");
    assert!((l - l0).norm() <= 1e-11 * l0.norm(), "{l} {l0}");
    assert!(ke <= ke0 * (1.0 + 1e-13), "{ke} > {ke0}");
    assert!((ke - ke0).abs() <= 1e-12 * ke0);
    // The cut plane contains the force line: both fragments' centroids lie off it on opposite
    // sides, and each fragment is a valid convex polyhedron of the project (validity.rs).
    for b in &fr {
        assert!(bloks3d::geom::validity::shape_defect(&b.shape.corners, &b.shape.faces).is_none());
        assert!(b.mass > 0.1 * m0);
    }
    // dmin above both fragments' sizes: both leave as fines, their mass booked.
    let mut w = world(9.81, 0.0);
    let i = cube_at(&mut w, Vec3::new(C, C, C), rot);
    w.set_breakage(0, Breakage { dmin: 2.0, ..BRK }, 1)
        .expect("brkg");
    let rep = w.split_stone(i, &load).expect("split");
    assert!(rep.fragments.is_empty() && rep.fines.len() == 2);
    let st = w.break_state();
    assert_eq!(st.fines_count, 2);
    assert!((st.fines_mass - RHO).abs() <= 1e-12 * RHO);
    assert_eq!(w.block_count(), 0);
}

/// The Weibull MLE of (m, σ_c) from failure stresses x_k: the root of
/// Σx^m ln x / Σx^m − 1/m − mean(ln x) = 0, then σ_c = (mean x^m)^(1/m).
fn weibull_mle(x: &[f64]) -> (f64, f64) {
    let lx: Vec<f64> = x.iter().map(|v| v.ln()).collect();
    let mean_l = lx.iter().sum::<f64>() / x.len() as f64;
    let g = |m: f64| {
        let (mut a, mut b) = (0.0, 0.0);
        for (v, l) in x.iter().zip(&lx) {
            let t = v.powf(m);
            a += t * l;
            b += t;
        }
        a / b - 1.0 / m - mean_l
    };
    let (mut lo, mut hi) = (0.05, 100.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if g(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let m = 0.5 * (lo + hi);
    let sc = (x.iter().map(|v| v.powf(m)).sum::<f64>() / x.len() as f64).powf(1.0 / m);
    (m, sc)
}

/// Survival statistics of 400 single-stone crushing tests: 400 unit cubes apart on a floor,
/// all crushed by one descending platen (each sees the same rising F); every stone's failure
/// stress σ = F/d² at its break, fitted by maximum likelihood to P(σ) = exp(−(σ/σ_c)^m),
/// recovers m and σ_c = σ₀(d) = σ₀(d/d₀)^(−3/m) within 10% (fragments are fines: dmin above
/// the halves' size).
#[test]
fn survival_statistics_recover_the_weibull_modulus_and_strength() {
    let mut w = world(9.81, 0.3);
    let n = 20;
    for a in 0..n {
        for b in 0..n {
            let at = Vec3::new(
                C - 30.0 + 3.0 * a as f64,
                C - 30.0 + 3.0 * b as f64,
                C + 0.5,
            );
            cube_at(&mut w, at, UnitQuaternion::identity());
        }
    }
    platens(&mut w, 1e-3, 0.01);
    let brk = Breakage { dmin: 1.2, ..BRK };
    w.set_breakage(0, brk, 2026).expect("brkg");
    let d = w.blocks()[0].size();
    let mut fail = Vec::new();
    w.begin_run();
    for _ in 0..40_000 {
        let broken = w.break_state().breaks;
        w.step().expect("step");
        if w.break_state().breaks > broken {
            for i in 0..n * n {
                if !w.blocks()[i].alive && fail.len() < n * n {
                    let f = load_on(&w, i);
                    if f > 0.0 {
                        fail.push(f / (d * d));
                    }
                }
            }
        }
        if w.block_count() == 0 {
            break;
        }
    }
    assert_eq!(fail.len(), n * n, "every stone broke once");
    assert_eq!(w.break_state().fines_count, 2 * (n * n) as u64);
    let (m, sc) = weibull_mle(&fail);
    let want_sc = brk.sigma0_at(d);
    eprintln!("fitted m = {m:.3} (5), σ_c = {sc:.0} Pa ({want_sc:.0})");
    assert!((m - brk.m).abs() <= 0.1 * brk.m, "m = {m}");
    assert!((sc - want_sc).abs() <= 0.1 * want_sc, "σ_c = {sc}");
}

fn breaking_pile() -> World {
    let mut w = dropped_pile(&PileSpec {
        blocks: 80,
        gravity: 50.0,
        kn: 2e6,
        ..PileSpec::default()
    })
    .expect("pile");
    w.set_breakage(
        0,
        Breakage {
            sigma0: 40.0,
            d0: 1.0,
            m: 3.0,
            dmin: 0.3,
        },
        11,
    )
    .expect("brkg");
    w
}

fn pile_hash(threads: usize, steps: u64) -> (String, u64) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool");
    pool.install(|| {
        let mut w = breaking_pile();
        w.begin_run();
        w.run(steps, |_| true).expect("run");
        (w.state_hash_hex(), w.break_state().breaks)
    })
}

/// Determinism with breakage: the same state to the bit (strengths, splits, fragments) on 1 and
/// 2 threads.
#[test]
fn breakage_is_thread_count_independent() {
    let (h1, b1) = pile_hash(1, 1500);
    let (h2, b2) = pile_hash(2, 1500);
    eprintln!("pile: {b1} splits");
    assert!(b1 > 0, "the pile breaks stones");
    assert_eq!((h1, b1), (h2, b2));
}

/// The breakage state is complete in the world's serial form (restart format 4): a round trip
/// before the breaks continues through them to the same state, bit for bit.
#[test]
fn a_break_after_a_round_trip_is_bit_exact() {
    let mut w = breaking_pile();
    w.begin_run();
    w.run(300, |_| true).expect("run");
    let broken = w.break_state().breaks;
    let bytes = w.state_bytes();
    let (mut copy, _): (World, usize) =
        bincode::serde::decode_from_slice(&bytes, bincode::config::standard()).expect("decode");
    copy.refresh_derived();
    assert_eq!(copy.state_hash_hex(), w.state_hash_hex());
    w.run(1200, |_| true).expect("run");
    copy.run(1200, |_| true).expect("run");
    eprintln!(
        "round trip: {broken} splits before, {} after",
        w.break_state().breaks
    );
    assert!(
        w.break_state().breaks > broken,
        "breaks after the round trip"
    );
    assert_eq!(copy.state_hash_hex(), w.state_hash_hex());
    assert_eq!(copy.break_state(), w.break_state());
}

/// Off unless set: a world without BRKG has no breakage table or state.
#[test]
fn worlds_without_brkg_never_break() {
    let mut w = dropped_pile(&PileSpec {
        blocks: 30,
        ..PileSpec::default()
    })
    .expect("pile");
    w.begin_run();
    w.run(300, |_| true).expect("run");
    assert!(!w.breakage().any());
    assert_eq!(w.break_state(), &Default::default());
    assert_eq!(w.stone_strength(0), None);
}

fn bloks3d(args: &[&str]) -> (i32, String, String) {
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_bloks3d"))
        .args(args)
        .output()
        .expect("bloks3d runs");
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// `bloks3d check` reports each bad BRKG value with file:line:column (negative strength, d0 = 0,
/// m ≤ 0, dmin < 0, unknown material), and `bloks3d fmt` writes a BRKG deck back to the same
/// tree (parse(fmt(x)) = parse(x): formatting the output again changes nothing).
#[test]
fn brkg_values_are_checked_and_written_back() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let seed = root.join("fuzz/seeds/breakage.deck");
    let (code, out, err) = bloks3d(&["check", seed.to_str().unwrap()]);
    assert_eq!(code, 1, "{out}{err}");
    let all = format!("{out}{err}");
    for (line_col, what) in [
        ("breakage.deck:21:3", "sigma0: must be positive, found -3"),
        ("breakage.deck:22:12", "m: must be positive, found 0"),
        (
            "breakage.deck:23:14",
            "dmin: must not be negative, found -0.01",
        ),
        ("breakage.deck:24:7", "d0: must be positive, found 0"),
        ("breakage.deck:25:1", "material index 4 is out of range"),
    ] {
        assert!(
            all.lines()
                .any(|l| l.contains(line_col) && l.contains(what)),
            "{line_col} {what}:\n{all}"
        );
    }
    let deck = root.join("decks/mech-breakage.deck");
    let (code, once, err) = bloks3d(&["fmt", deck.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        once.contains("BRKG\n") && once.contains("0 200000 0.05 5 0.035"),
        "{once}"
    );
    let tmp = tempfile::tempdir().expect("tmp");
    let f = tmp.path().join("mech-breakage.deck");
    std::fs::write(&f, &once).expect("write");
    let (code, twice, err) = bloks3d(&["fmt", f.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(once, twice);
    let (code, _, err) = bloks3d(&["check", f.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
}
