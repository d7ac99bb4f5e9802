//! A run folder as a run leaves it, from a synthetic model (two cubes, one contact, one plane,
//! one master) written at three events: the VTK series read by a real VTK reader (Python's
//! meshio), the original's files read by the appendix C readers' logic (unit tests in
//! `io::legacy`), the CSV histories, the run log, and `bloks3d plot` images.
//!
//! The reader checks need Python 3 with `python3 -m pip install meshio==5.3.5 vtk==9.5.2`.
//! Without python3 or a package, each is skipped with a `*** SKIPPED ... ***` line on stderr that
//! names the package and its install command, except under CI (`CI` set), where it fails.

use bloks3d::geom::Vec3;
use bloks3d::io::legacy::LegacyOptions;
use bloks3d::io::outputs::{OutputOptions, RunOutputs};
use bloks3d::io::snapshot::*;
use std::fs;
use std::path::Path;
use std::process::Command;

fn cube(id: usize, c: Vec3, material: usize) -> BlockView {
    let h = 0.05;
    let mut corners = Vec::new();
    for &z in &[-h, h] {
        for &(x, y) in &[(-h, -h), (h, -h), (h, h), (-h, h)] {
            corners.push(c + Vec3::new(x, y, z));
        }
    }
    let faces = vec![
        vec![0, 3, 2, 1],
        vec![4, 5, 6, 7],
        vec![0, 1, 5, 4],
        vec![1, 2, 6, 5],
        vec![2, 3, 7, 6],
        vec![3, 0, 4, 7],
    ];
    let mass = 2.65;
    let i = mass * 0.02 / 12.0;
    BlockView {
        id,
        material,
        shape: 0,
        master: None,
        fixed: false,
        corners,
        faces,
        centroid: c,
        velocity: Vec3::new(0.0, 0.0, -0.1 * id as f64),
        angular_velocity: Vec3::zeros(),
        displacement: Vec3::zeros(),
        size: 0.1,
        mass,
        principal_moments: Vec3::new(i, i, i),
        principal_axes: [Vec3::x(), Vec3::y(), Vec3::z()],
        constant_force: Vec3::new(0.0, 0.0, -9.81 * mass),
    }
}

/// Two cubes stacked on a floor plane; block 0 is the one piece of master 0; one real
/// contact with 4 points between them.
fn snapshot(cycle: u64) -> Snapshot {
    let mut b0 = cube(0, Vec3::new(0.5, 0.5, 0.05), 0);
    b0.master = Some(0);
    let b1 = cube(1, Vec3::new(0.5, 0.5, 0.149 - 1e-5 * cycle as f64), 1);
    let points = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
        .iter()
        .map(|&(x, y)| ContactPointView {
            point: Vec3::new(0.5 + 0.05 * x, 0.5 + 0.05 * y, 0.0995),
            overlap: -0.001,
            normal_force: 6.5,
            shear_force: Vec3::new(0.3, 0.4, 0.0),
        })
        .collect();
    Snapshot {
        cycle,
        time: cycle as f64 * 1e-4,
        dt: 1e-4,
        two_d: false,
        domain_min: Vec3::zeros(),
        domain_max: Vec3::new(1.0, 1.0, 1.0),
        blocks: vec![b0, b1],
        contacts: vec![ContactView {
            a: 1,
            b: 0,
            a_kind: BodyKind::Individual,
            b_kind: BodyKind::Slave,
            real: true,
            gap: -0.001,
            slipped: false,
            normal: Vec3::new(0.0, 0.0, -1.0),
            plane_point: Vec3::new(0.5, 0.5, 0.0995),
            normal_force: 26.0,
            shear_force: Vec3::new(1.2, 1.6, 0.0),
            points,
        }],
        masters: vec![MasterView {
            id: 0,
            material: 0,
            centroid: Vec3::new(0.5, 0.5, 0.05),
            velocity: Vec3::zeros(),
            angular_velocity: Vec3::zeros(),
            displacement: Vec3::zeros(),
            pieces: vec![0],
            mean_force: None,
        }],
        planes: vec![PlaneView {
            id: 0,
            material: 0,
            point: Vec3::new(0.5, 0.5, 0.0),
            normal: Vec3::new(0.0, 0.0, 1.0),
            velocity: Vec3::zeros(),
        }],
        mech: None,
        breakage: None,
        periodic: None,
    }
}

/// Writes a run folder the way a run writes it: every event is both an NPRINT and an NPLOT.
fn write_run(out: &Path) {
    let opts = OutputOptions {
        vtk: true,
        legacy: LegacyOptions {
            output: Some(out.join("quick.out")),
            plot: Some(out.join("quick.plt")),
            matlab: true,
            vect_block: None,
            keep_series: false,
        },
        track: vec![1],
        shear_held: None,
    };
    let mut o = RunOutputs::create(out, &opts, 0).unwrap();
    o.log()
        .echo_deck("quick.deck", "1\nRUNN\n300 100 100 300\n")
        .unwrap();
    o.log().command(1, "RUNN", "300 cycles").unwrap();
    o.legacy().echo("RUNN").unwrap();
    for c in [100, 200, 300] {
        let s = snapshot(c);
        o.on_plot(&s).unwrap();
        let row = o.on_print(&s).unwrap();
        assert_eq!((row.cycle, row.contacts), (c, 1));
    }
    o.finish(1e-4).unwrap();
}

const READER: &str = r#"
import sys, os, xml.etree.ElementTree as ET
import meshio
out = sys.argv[1]
def check(pvd):
    root = ET.parse(pvd).getroot()
    sets = root.findall("./Collection/DataSet")
    print("pvd", os.path.basename(pvd), len(sets))
    for d in sets:
        f = os.path.join(os.path.dirname(pvd), d.get("file"))
        m = meshio.read(f)
        ncells = sum(len(c.data) for c in m.cells)
        kinds = ",".join(sorted(set(c.type for c in m.cells)))
        print("file", d.get("name"), d.get("timestep"), len(m.points), ncells, kinds)
        for k, v in sorted(m.cell_data.items()):
            rows = sum(len(x) for x in v)
            comps = v[0].shape[1] if v[0].ndim > 1 else 1
            print("cell", d.get("name"), k, rows, comps)
        for k, v in sorted(m.point_data.items()):
            comps = v.shape[1] if v.ndim > 1 else 1
            print("point", d.get("name"), k, len(v), comps)
        if d.get("name") == "contacts":
            print("force", d.get("timestep"), " ".join(repr(float(x)) for x in m.point_data["force"]))
check(os.path.join(out, "run.pvd"))
for part in ["blocks", "contacts", "masters", "planes"]:
    check(os.path.join(out, "vtk", part + ".pvd"))
"#;

/// Whether `python3` can import `module`; else why not, naming the package and the command that
/// installs it (`pin`, the version CI installs).
fn python_module(module: &str, pin: &str) -> Result<(), String> {
    let install = format!("install it with `python3 -m pip install {pin}`");
    let o = Command::new("python3")
        .args(["-c", &format!("import {module}")])
        .output()
        .map_err(|e| {
            format!("python3 is not runnable ({e}); {install} after installing Python 3")
        })?;
    if o.status.success() {
        Ok(())
    } else {
        let err = String::from_utf8_lossy(&o.stderr);
        Err(format!(
            "python3 cannot import {module} ({}); {install}",
            err.trim().lines().last().unwrap_or("")
        ))
    }
}

/// A reader check that cannot run: fails under CI (`CI` set), else says so on the process's
/// stderr, past the test harness's capture, so that the skip shows in `cargo test`'s output.
fn skip_loudly(check: &str, why: &str) {
    if std::env::var_os("CI").is_some() {
        panic!("CI must run {check}: {why}");
    }
    use std::io::Write as _;
    let _ = writeln!(std::io::stderr(), "\n*** SKIPPED {check}: {why} ***\n");
}

/// Issue 18 point 12: a missing Python package makes a loud skip that names the package and
/// the command that installs it.
#[test]
fn a_missing_python_package_names_itself_and_its_install_command() {
    let e = python_module("bloks3d_no_such_module", "bloks3d-no-such==1.0").unwrap_err();
    assert!(
        e.contains("bloks3d_no_such_module")
            && e.contains("python3 -m pip install bloks3d-no-such==1.0"),
        "{e}"
    );
}

/// The VTK series loads in meshio with the right counts: 3 events × 4 parts in `run.pvd`,
/// 3 per part series; blocks 16 points in 2 polyhedron cells with every cell field; contacts
/// 4 points with force vectors; 1 master; 1 plane polygon of 4 corners.
#[test]
fn vtk_series_loads_in_meshio() {
    if let Err(why) = python_module("meshio", "meshio==5.3.5") {
        skip_loudly("vtk_series_loads_in_meshio (the meshio reader check)", &why);
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    write_run(dir.path());
    let o = Command::new("python3")
        .args(["-c", READER])
        .arg(dir.path())
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "reader failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let lines: Vec<&str> = stdout.lines().collect();
    let has = |l: &str| lines.contains(&l);
    assert!(has("pvd run.pvd 12"), "{stdout}");
    for part in ["blocks", "contacts", "masters", "planes"] {
        assert!(has(&format!("pvd {part}.pvd 3")), "{stdout}");
    }
    // Every file line appears once in run.pvd and once in the part series: 2 × 3 per part.
    let count = |prefix: &str| lines.iter().filter(|l| l.starts_with(prefix)).count();
    for (part, tail) in [
        ("blocks", " 16 2 polyhedron8"),
        ("contacts", " 4 4 vertex"),
        ("masters", " 1 1 vertex"),
        ("planes", " 4 1 polygon"),
    ] {
        let files: Vec<&&str> = lines
            .iter()
            .filter(|l| l.starts_with(&format!("file {part} ")))
            .collect();
        assert_eq!(files.len(), 6, "{part}: {stdout}");
        assert!(files.iter().all(|l| l.ends_with(tail)), "{part}: {stdout}");
    }
    for (field, comps) in [
        ("id", 1),
        ("material", 1),
        ("shape", 1),
        ("master", 1),
        ("velocity", 3),
        ("angular_velocity", 3),
        ("displacement", 3),
        ("size", 1),
        ("mass", 1),
    ] {
        assert_eq!(
            count(&format!("cell blocks {field} 2 {comps}")),
            6,
            "{field}: {stdout}"
        );
    }
    for (field, comps) in [
        ("force", 1),
        ("normal_force", 1),
        ("shear_force", 1),
        ("force_vector", 3),
        ("normal_force_vector", 3),
        ("shear_force_vector", 3),
        ("overlap", 1),
    ] {
        assert_eq!(
            count(&format!("point contacts {field} 4 {comps}")),
            6,
            "{field}: {stdout}"
        );
    }
    assert_eq!(count("point masters contact_force 1 3"), 6, "{stdout}");
    assert_eq!(count("cell planes contact_force 1 3"), 6, "{stdout}");
    // |force on B| = |(0, 0, −6.5) − (0.3, 0.4, 0)| = √(6.5² + 0.5²) at every point.
    let f = (6.5f64 * 6.5 + 0.25).sqrt();
    let line = lines.iter().find(|l| l.starts_with("force 0.01 ")).unwrap();
    for v in line.split_whitespace().skip(2) {
        assert!((v.parse::<f64>().unwrap() - f).abs() < 1e-12, "{line}");
    }
}

/// Every file of the run folder exists and holds what it should; `bloks3d plot` renders a PNG
/// and an SVG per history column and a picture of the blocks, and the PNGs decode.
#[test]
fn run_folder_and_plots() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path();
    write_run(out);
    if let Some(keep) = std::env::var_os("BLOKS3D_KEEP_PLOTS") {
        // Debug aid: also leave a copy of the run folder at $BLOKS3D_KEEP_PLOTS.
        let keep = std::path::PathBuf::from(keep);
        write_run(&keep);
    }
    for f in [
        "run.pvd",
        "vtk/blocks.pvd",
        "vtk/blocks_000000300.vtu",
        "vtk/planes_000000100.vtu",
        "quick.out",
        "quick.plt",
        "vect.txt",
        "v3d.dat",
        "history.csv",
        "masters.csv",
        "blocks.csv",
        "thermo.csv",
        "run.log",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let out_file = fs::read_to_string(out.join("quick.out")).unwrap();
    assert_eq!(out_file.matches("ITEM: A B gap").count(), 3);
    assert_eq!(out_file.matches("\nPair\n").count(), 3);
    let plt = fs::read_to_string(out.join("quick.plt")).unwrap();
    assert_eq!(plt.matches("ITEMS: PARTICLES\n2\n").count(), 3);
    let hist = fs::read_to_string(out.join("history.csv")).unwrap();
    assert_eq!(hist.lines().count(), 4);
    let log = fs::read_to_string(out.join("run.log")).unwrap();
    assert!(log.contains("    3 | 300 100 100 300"));
    assert_eq!(
        log.lines()
            .filter(|l| l.trim_start().starts_with("300 "))
            .count(),
        1
    );

    let o = Command::new(env!("CARGO_BIN_EXE_bloks3d"))
        .args(["plot"])
        .arg(out)
        .args(["--width", "400", "--height", "300"])
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "plot failed: {}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    let plots = out.join("plots");
    for f in [
        "history_kinetic_energy",
        "history_contacts",
        "masters_fz",
        "blocks_z",
        "thermo_cycles_per_s",
        "view_000000300",
    ] {
        let png = plots.join(format!("{f}.png"));
        let img = image::open(&png).unwrap_or_else(|e| panic!("{}: {e}", png.display()));
        assert_eq!((img.width(), img.height()), (400, 300));
        let svg = fs::read_to_string(plots.join(format!("{f}.svg"))).unwrap();
        assert!(
            svg.contains("<svg") && svg.contains("<text"),
            "{f}.svg has no text"
        );
    }
    // Chart captions are drawn with the embedded font: dark pixels in the PNG's title band
    // (above the plot frame, which starts below 40 px).
    let chart = image::open(plots.join("history_kinetic_energy.png"))
        .unwrap()
        .to_rgb8();
    let ink = (0..chart.width())
        .flat_map(|x| (0..30).map(move |y| (x, y)))
        .filter(|&(x, y)| chart.get_pixel(x, y).0.iter().all(|&c| c < 100))
        .count();
    assert!(ink > 50, "no caption text in the PNG ({ink} dark pixels)");
    // The blocks picture is not blank: some pixels are neither white nor black.
    let img = image::open(plots.join("view_000000300.png"))
        .unwrap()
        .to_rgb8();
    let coloured = img
        .pixels()
        .filter(|p| p.0 != [255, 255, 255] && !(p.0[0] == p.0[1] && p.0[1] == p.0[2]))
        .count();
    assert!(coloured > 1000, "only {coloured} coloured pixels");
    // The legacy plot file pictures too.
    let o = Command::new(env!("CARGO_BIN_EXE_bloks3d"))
        .args(["plot"])
        .arg(out)
        .args([
            "--width",
            "400",
            "--height",
            "300",
            "--view",
            "xz",
            "--snapshot",
        ])
        .arg(out.join("quick.plt"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(plots.join("view_quick.png").is_file());
}

/// Issue 8 end to end: a quick deck run with `--legacy --matlab` leaves a `.pvd` series that
/// meshio loads with one polyhedron cell per live block, the original's output and plot files
/// and the appendix C inputs that their readers parse (outputs.md (the original's files), appendix C.1/C.3), the
/// run log with its thermo table, the histories, and the plots of `bloks3d plot`.
#[test]
fn quick_deck_run_leaves_every_output() {
    use bloks3d::io::legacy::readers;
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("dq");
    let root = env!("CARGO_MANIFEST_DIR");
    let o = Command::new(env!("CARGO_BIN_EXE_bloks3d"))
        .current_dir(root)
        .args([
            "run",
            "decks/drop-quick.deck",
            "--quiet",
            "--legacy",
            "--matlab",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [
        "run.pvd",
        "vtk/blocks.pvd",
        "vtk/contacts.pvd",
        "vtk/planes.pvd",
        "drop-quick.out",
        "drop-quick.plt",
        "vect.txt",
        "v3d.dat",
        "history.csv",
        "masters.csv",
        "thermo.csv",
        "run.log",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    // The library gives each type's corner count, as for any reader of these files.
    let lib =
        bloks3d::shape::Library::read(&std::path::Path::new(root).join("libraries/poly12.lib"))
            .unwrap();
    let corners = |t: i64| lib.particles[(t - 1) as usize].shape.corners.len();
    let plt = fs::read_to_string(out.join("drop-quick.plt")).unwrap();
    let prints = readers::read_plot(&plt, corners).unwrap();
    assert!(!prints.is_empty());
    let live_last = prints.last().unwrap().len();
    assert!(live_last > 0 && live_last <= 32, "{live_last}");
    let outf = fs::read_to_string(out.join("drop-quick.out")).unwrap();
    let cprints = readers::read_output(&outf).unwrap();
    assert!(!cprints.is_empty());
    assert!(
        cprints.iter().any(|p| !p.is_empty()),
        "no contact in any print"
    );
    // Every contact is a real one with at least one point, between live blocks or a wall.
    for c in cprints.iter().flatten() {
        assert!(c.gap < 0.0 && !c.points.is_empty(), "{c:?}");
    }
    let vect = fs::read_to_string(out.join("vect.txt")).unwrap();
    let recs = readers::read_vect(&vect).unwrap();
    assert_eq!(recs.len(), cprints.last().unwrap().len());
    let v3d = fs::read_to_string(out.join("v3d.dat")).unwrap();
    let parts = readers::read_v3d(&v3d, live_last, corners).unwrap();
    assert_eq!(parts.len(), live_last);
    let log = fs::read_to_string(out.join("run.log")).unwrap();
    assert!(log.contains("RUNN"), "{log}");
    let thermo = fs::read_to_string(out.join("thermo.csv")).unwrap();
    assert!(thermo.lines().count() > 2);

    // VTK's own XML reader loads every file of the series (meshio 5.3.5 cannot: it splits
    // polyhedra of different corner counts into blocks but not their cell data); the last blocks
    // file has one polyhedron cell per live block, with the issue's cell fields.
    let has_vtk = match python_module("vtk", "vtk==9.5.2") {
        Ok(()) => true,
        Err(why) => {
            skip_loudly(
                "quick_deck_run_leaves_every_output's VTK XML reader check",
                &why,
            );
            false
        }
    };
    if has_vtk {
        let script = r#"
import sys, os, vtk, xml.etree.ElementTree as ET
out = sys.argv[1]
def load(f):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(f)
    r.Update()
    if r.GetErrorCode() != 0:
        raise SystemExit("cannot read " + f)
    return r.GetOutput()
for part in ["blocks", "contacts", "masters", "planes"]:
    for d in ET.parse(os.path.join(out, "vtk", part + ".pvd")).getroot().iter("DataSet"):
        load(os.path.join(out, "vtk", d.get("file")))
files = [d.get("file") for d in ET.parse(os.path.join(out, "vtk", "blocks.pvd")).getroot().iter("DataSet")]
g = load(os.path.join(out, "vtk", files[-1]))
types = set(g.GetCellType(i) for i in range(g.GetNumberOfCells()))
cd = g.GetCellData()
names = sorted(cd.GetArrayName(i) for i in range(cd.GetNumberOfArrays()))
print(len(files), g.GetNumberOfCells(), sorted(types), ",".join(names))
"#;
        let o = Command::new("python3")
            .args(["-c", script])
            .arg(&out)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "vtk: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let s = String::from_utf8_lossy(&o.stdout);
        let v: Vec<&str> = s.split_whitespace().collect();
        assert!(v[0].parse::<usize>().unwrap() >= 2, "{s}");
        assert_eq!(v[1].parse::<usize>().unwrap(), live_last, "{s}");
        assert_eq!(v[2], "[42]", "VTK_POLYHEDRON cells: {s}");
        for f in [
            "id",
            "material",
            "velocity",
            "angular_velocity",
            "displacement",
            "size",
            "shape",
        ] {
            assert!(v[3].split(',').any(|n| n == f), "{f}: {s}");
        }
    }

    let o = Command::new(env!("CARGO_BIN_EXE_bloks3d"))
        .arg("plot")
        .arg(&out)
        .args(["--width", "400", "--height", "300"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let pngs = fs::read_dir(out.join("plots"))
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "png")
        })
        .count();
    assert!(pngs >= 3, "{pngs} PNGs");
}

/// Issue 12 point 3: what the outputs report is the force the engine applied. On a settling
/// pile with a two-stone master: each contact's per-point forces (`ContactReport`) sum to the
/// force the engine put on A, bit for bit, and the master force `masters.csv` writes (summed
/// from the snapshot's per-point forces) equals the engine's own resultant on the slaves.
#[test]
fn output_forces_are_the_forces_the_engine_applied() {
    use bloks3d::commands::session::snapshot_of;
    use bloks3d::engine::scenario::{PileSpec, dropped_pile};
    let mut w = dropped_pile(&PileSpec {
        blocks: 60,
        gravity: 200.0,
        kn: 2e6,
        agitation: 0.2,
        drop_speed: 0.5,
        gldgrt: 0.02,
        ..PileSpec::default()
    })
    .expect("pile");
    let m = w.add_master_of_blocks(vec![1, 2], 0).expect("master");
    w.begin_run();
    w.run(2500, |_| true).expect("run");
    let mut with_dashpot = 0;
    for c in w.contacts() {
        let n = c.plane.normal;
        let mut sum = Vec3::zeros();
        for p in &c.point_forces {
            if p.normal > 0.0 {
                sum += p.on_a(&n);
            }
        }
        assert_eq!(sum, c.force_a, "contact {} – {:?}", c.a, c.b);
        if c.point_forces.iter().map(|p| p.normal).sum::<f64>() != c.normal_sum {
            with_dashpot += 1;
        }
    }
    assert!(w.contact_count() > 20, "{}", w.contact_count());
    assert!(
        with_dashpot > 0,
        "the dashpots must show in the point forces"
    );
    let mut s = Snapshot::empty();
    snapshot_of(&w, &[], &mut s);
    let view = s.masters.iter().find(|v| v.id == m).expect("master view");
    let (f_out, _) = s.master_resultant(view);
    let (f_engine, _) = w.master_contact_force(m).expect("master");
    assert!(f_engine.norm() > 0.0, "the master must be in contact");
    assert!(
        (f_out - f_engine).norm() <= 1e-9 * f_engine.norm(),
        "output {f_out:?} against engine {f_engine:?}"
    );
}
