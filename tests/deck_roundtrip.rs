//! `parse(fmt(x)) == parse(x)`: for every deck in `decks/`, and for generated decks (proptest)
//! written in the original's layouts with every number form. Also a bounded "no panic" run of
//! the parser and validator over mutated decks (the in-tree companion of `fuzz/`).

use bloks3d::commands::Dialect;
use bloks3d::commands::registry::{self, Listing, ParseOptions};
use bloks3d::deck::{Diag, SourceFile};
use proptest::prelude::*;

fn parse(name: &str, text: &str) -> (Listing, Vec<Diag>) {
    registry::parse(
        &SourceFile::new(name, text),
        &ParseOptions {
            dialect: Dialect::Auto,
        },
    )
}

fn assert_round_trip(name: &str, text: &str) {
    let (a, da) = parse(name, text);
    let errs: Vec<_> = da
        .iter()
        .filter(|d| d.is_error())
        .map(|d| d.message.clone())
        .collect();
    assert!(errs.is_empty(), "{name}: parse errors {errs:#?}\n{text}");
    let f1 = registry::fmt_listing(&a);
    let (b, db) = parse(name, &f1);
    let errs: Vec<_> = db
        .iter()
        .filter(|d| d.is_error())
        .map(|d| d.message.clone())
        .collect();
    assert!(
        errs.is_empty(),
        "{name}: errors in fmt output {errs:#?}\n{f1}"
    );
    assert!(
        a == b,
        "{name}: parse(fmt(x)) != parse(x)\n--- x ---\n{text}\n--- fmt ---\n{f1}"
    );
    // fmt is a fixed point after one pass.
    assert_eq!(registry::fmt_listing(&b), f1, "{name}: fmt not idempotent");
}

/// Every deck in decks/ survives the round trip.
#[test]
fn decks_round_trip() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/decks");
    let mut n = 0;
    for e in std::fs::read_dir(dir).expect("decks/") {
        let p = e.expect("entry").path();
        if p.extension().is_some_and(|x| x == "deck") {
            let text = std::fs::read_to_string(&p).expect("read");
            assert_round_trip(&p.display().to_string(), &text);
            n += 1;
        }
    }
    assert!(n >= 2, "expected the shear-box and perf decks");
}

// ----- generated decks ----------------------------------------------------------------------

/// A real written in one of the forms a C or Fortran deck may hold.
fn real() -> impl Strategy<Value = String> {
    let v = prop_oneof![
        -1.0e7..1.0e7f64,
        -1.0..1.0f64,
        (-50i32..50).prop_map(f64::from),
        Just(0.0),
        Just(-0.0)
    ];
    (v, 0..6u8).prop_map(|(v, form)| match form {
        0 => format!("{v:?}"),
        1 => format!("{v:e}"),
        2 => format!("{v:E}").replace('E', "D"),
        3 if v.fract() == 0.0 && v.abs() < 1e6 => format!("{:+}", v as i64),
        4 if v.abs() < 1.0 && v != 0.0 => {
            let s = format!("{v:?}");
            s.replacen("0.", ".", 1)
        }
        5 => format!("{:.3E}", v).replace("E", "E+").replace("E+-", "E-"),
        _ => format!("{v}"),
    })
}
fn reals(n: usize) -> impl Strategy<Value = String> {
    proptest::collection::vec(real(), n).prop_map(|v| v.join(" "))
}
fn int(lo: i64, hi: i64) -> impl Strategy<Value = String> {
    (lo..=hi).prop_map(|v| v.to_string())
}
/// Optional trailing annotation after a complete record (tolerant rule) or a `//` comment.
fn tail() -> impl Strategy<Value = &'static str> {
    prop_oneof![
        Just(""),
        Just(""),
        Just(" (note 1 to 2)"),
        Just(" // field note")
    ]
}

fn init() -> impl Strategy<Value = (String, usize)> {
    (1usize..=3, 0usize..=3).prop_flat_map(|(nmat, npts)| {
        let npairs = nmat * (nmat + 1) / 2;
        (
            proptest::collection::vec((reals(3), tail()), nmat),
            proptest::collection::vec((reals(3), tail()), npairs),
            reals(3),
            reals(4),
            proptest::collection::vec(reals(2), npts),
            reals(4),
            (int(1, 50), int(1, 50), int(1, 50), real()),
        )
            .prop_map(move |(m, c, g, s, gr, d, (ix, iy, iz, b))| {
                let mut t = format!("INIT\n// NMAT\n{nmat}\n");
                t += &m
                    .iter()
                    .map(|(r, tl)| format!("{r}{tl}\n"))
                    .collect::<String>();
                t += "// pairs\n";
                t += &c
                    .iter()
                    .map(|(r, tl)| format!("{r}{tl}\n"))
                    .collect::<String>();
                t += &format!("{g}\n{s}\n{npts}\n");
                t += &gr.iter().map(|r| format!("{r}\n")).collect::<String>();
                t += &format!("{d}\n{ix} {iy} {iz} {b}\n");
                (t, nmat)
            })
            .boxed()
    })
}

fn master_bc(always_speed: bool) -> impl Strategy<Value = String> {
    prop_oneof![
        3 => legacy_master_bc(always_speed).boxed(),
        1 => extension_master_bc().boxed(),
    ]
}
/// A bloks3d extension record (docs/loading.md): 10 servo `target gain vmax [area]`, 11 pulse
/// `amplitude frequency rest duration`, 12 table `scale FILE`.
fn extension_master_bc() -> impl Strategy<Value = String> {
    (
        10i64..=12,
        0i64..=1,
        int(-1, 2),
        reals(3),
        proptest::collection::vec(real(), 4),
        prop_oneof![
            Just("hist.csv"),
            Just("loads/pulse_1.txt"),
            Just("../h.CSV")
        ],
    )
        .prop_map(|(bt, ft, node, d, v, file)| {
            let n = match (bt, ft) {
                (10, 1) | (11, _) => 4,
                (10, _) => 3,
                _ => 1,
            };
            let mut s = format!("{bt} {ft} {node} {d} {}", v[..n].join(" "));
            if bt == 12 {
                s += &format!(" {file}");
            }
            s
        })
}
fn legacy_master_bc(always_speed: bool) -> impl Strategy<Value = String> {
    (
        int(0, 2),
        0i64..=1,
        int(-1, 2),
        reals(3),
        real(),
        real(),
        real(),
    )
        .prop_map(move |(bt, ft, node, d, v, sp, du)| {
            let mut s = format!("{bt} {ft} {node} {d} {v}");
            if always_speed || !(bt == "2" && ft == 0) {
                s += &format!(" {sp}");
                if ft == 1 {
                    s += &format!(" {du}");
                }
            }
            s
        })
}
fn bc_list(always_speed: bool) -> impl Strategy<Value = String> {
    proptest::collection::vec(master_bc(always_speed), 0..3).prop_map(|v| {
        let mut s = v.len().to_string();
        for b in v {
            s += "\n";
            s += &b;
        }
        s + "\n"
    })
}
fn boundary_bc() -> impl Strategy<Value = String> {
    (0i64..=1, reals(5), real()).prop_map(|(ft, r, du)| {
        if ft == 1 {
            format!("1 {r} {du}")
        } else {
            format!("0 {r}")
        }
    })
}

/// One command after INIT (3 materials are not assumed: indices are free, validation may fail,
/// parsing must not).
fn command() -> impl Strategy<Value = String> {
    prop_oneof![
        (int(1, 9), int(1, 9), int(1, 9), int(1, 9)).prop_map(|(a, b, c, d)| format!("RUNN\n{a} {b} {c} {d}\n")),
        Just("ZVEL\n".to_string()),
        int(0, 9).prop_map(|n| format!("WRST\nrst_{n}\n")),
        (int(0, 3), int(0, 3), reals(3)).prop_map(|(a, b, s)| format!("CBLK\n{a} {b} {s}\n")),
        (int(0, 2), proptest::collection::vec(reals(3), 0..4)).prop_map(|(m, p)| format!(
            "GENB\nLIBRARY\n{}\n{m}\n{}",
            p.len(),
            p.iter().map(|x| format!("{x}\n")).collect::<String>()
        )),
        (reals(3), reals(12)).prop_map(|(c, corners)| format!(
            "GENB\nFILE\n1\n2 0 4 -1 4 0\n{c}\n{corners}\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n3 1 2 3\n3 0 2 3\n3 0 1 3\n3 0 1 2\n"
        )),
        proptest::collection::vec((int(0, 20), int(-1, 1), int(0, 2), real(), reals(3), reals(3), bc_list(false)), 1..3).prop_map(|ms| {
            let mut s = format!("GENM\nLIBRARY\n{}\n", ms.len());
            for (p, t, m, sc, r, c, bcs) in ms {
                s += &format!("// {p}\n{p} {t} {m} {sc} {r}\n{c}\n{bcs}");
            }
            s
        }),
        prop_oneof![
            real().prop_map(|f| format!("TIMESTEP {f}")),
            (int(0, 2), int(0, 2), reals(3)).prop_map(|(i, j, r)| format!("CONTACTPROP {i} {j} {r}")),
            real().prop_map(|f| format!("TOLERANCE {f}")),
            real().prop_map(|f| format!("CTDGRT {f}")),
            real().prop_map(|f| format!("GLDGRT {f}")),
            reals(3).prop_map(|g| format!("GRAVITY {g}")),
            real().prop_map(|f| format!("EDISSIPATION {f}")),
            (prop_oneof![Just("BLOCK"), Just("BOUNDARY")], int(0, 3), int(0, 3), int(0, 2)).prop_map(|(k, a, b, m)| format!("MATERIALTYPE {k} {a} {b} {m}")),
            Just("NOSUCHKEY 1 2".to_string()),
        ]
        .prop_map(|l| format!("CHNG\n{l}\n")),
        proptest::collection::vec((int(0, 2), reals(3), reals(3), proptest::collection::vec(boundary_bc(), 0..3)), 0..3).prop_map(|bs| {
            let mut s = format!("ABND\n{}\n", bs.len());
            for (m, p, n, bcs) in bs {
                s += &format!("{m}\n{p}\n{n}\n{}\n", bcs.len());
                for b in bcs {
                    s += &format!("{b}\n");
                }
            }
            s
        }),
        proptest::collection::vec(int(0, 5), 1..4).prop_map(|v| format!("EBND\n{}\n{}\n", v.len(), v.join(" "))),
        proptest::collection::vec((int(0, 5), proptest::collection::vec(boundary_bc(), 0..3)), 1..3).prop_map(|ms| {
            let mut s = format!("MBND\n{}\n", ms.len());
            for (b, bcs) in ms {
                s += &format!("{b} {}\n", bcs.len());
                for x in bcs {
                    s += &format!("{x}\n");
                }
            }
            s
        }),
        proptest::collection::vec(prop_oneof![int(0, 5).prop_map(|b| format!("0 {b} -1")), (int(1, 2), int(0, 3), bc_list(true)).prop_map(|(f, m, l)| format!("{f} {m} {l}"))], 1..3)
            .prop_map(|es| format!("MBLK\n{}\n{}\n", es.len(), es.join("\n"))),
        (int(0, 5), int(0, 999), prop_oneof![Just("FORCE"), Just("MOMENT")], reals(3)).prop_map(|(b, c, k, v)| format!("AFRC\n{b} {c} {k} {v}\n")),
        real().prop_map(|h| format!("EHBK\n{h}\nZVEL\n")),
        // Later form; the height is written with a point so that the text fits one form only.
        (int(0, 2), -100.0..100.0f64).prop_map(|(d, h)| format!("EHBK\n{d}\n{h:?}\nZVEL\n")),
        proptest::collection::vec((int(0, 2), int(0, 2)), 0..4).prop_map(|p| format!(
            "SKCT\n{}\n{}",
            p.len(),
            p.iter().map(|(a, b)| format!("{a} {b}\n")).collect::<String>()
        )),
        reals(6).prop_map(|b| format!("EBKR\n{b}\n")),
        proptest::collection::vec((int(0, 3), bc_list(true)), 1..3).prop_map(|es| {
            let mut s = format!("CMBC\n{}\n", es.len());
            for (m, l) in es {
                s += &format!("{m} {l}");
            }
            s
        }),
        Just("OTPC\ncentroids.txt\n".to_string()),
        int(0, 9).prop_map(|b| format!("OTSC\n{b}\nvect.txt\n")),
        proptest::collection::vec((int(0, 3), int(0, 99), reals(3)), 0..3).prop_map(|v| format!(
            "AFDM\n{}\n{}",
            v.len(),
            v.iter().map(|(b, c, f)| format!("{b} {c} {f}\n")).collect::<String>()
        )),
        proptest::collection::vec((int(0, 3), int(0, 99), reals(6)), 0..3).prop_map(|v| format!(
            "AHFDM\n{}\n{}",
            v.len(),
            v.iter().map(|(b, c, f)| format!("{b} {c} {f}\n")).collect::<String>()
        )),
        // The model extensions [b] (docs/mechanisms.md): n, then 'mat1 mat2 values' per line.
        (
            prop_oneof![Just(("HRTZ", 1)), Just(("WEAR", 2)), Just(("PLST", 1))],
            proptest::collection::vec((int(0, 2), int(0, 2), reals(2), tail()), 0..4),
        )
            .prop_map(|((name, k), v)| format!(
                "{name}\n{}\n{}",
                v.len(),
                v.iter()
                    .map(|(a, b, r, t)| {
                        let vals: Vec<&str> = r.split(' ').take(k).collect();
                        format!("{a} {b} {}{t}\n", vals.join(" "))
                    })
                    .collect::<String>()
            )),
        // BRKG [b]: n, then 'mat sigma0 d0 m dmin' per line.
        proptest::collection::vec((int(0, 2), reals(4), tail()), 0..4).prop_map(|v| format!(
            "BRKG\n{}\n{}",
            v.len(),
            v.iter()
                .map(|(a, r, t)| format!("{a} {r}{t}\n"))
                .collect::<String>()
        )),
    ]
}

/// A listing of one or two decks: INIT (or RRST) and then random commands. A command that ends
/// with its own ZVEL counts two.
fn listing() -> impl Strategy<Value = String> {
    let deck = |first: BoxedStrategy<String>| {
        (first, proptest::collection::vec(command(), 0..6)).prop_map(|(f, cmds)| {
            let n = 1
                + usize::from(f.starts_with("INIT")) * 2
                + cmds.len()
                + cmds
                    .iter()
                    .filter(|c| c.ends_with("ZVEL\n") && c.starts_with("EHBK"))
                    .count();
            let cnfg = "CNFG\n2\nMAXBLOCKNUM 2000\nCP_METHOD FCP\n";
            format!("// njobs\n{}\n{cnfg}{f}{}", n + 1, cmds.concat())
        })
    };
    let first = init()
        .prop_flat_map(|(t, nmat)| {
            // Optionally AMAT right after INIT: one new material, NMAT + 1 contact records.
            (
                Just(t),
                proptest::option::of((reals(3), proptest::collection::vec(reals(3), nmat + 1))),
            )
        })
        .prop_map(|(t, amat)| match amat {
            Some((m, c)) => format!("{t}ZVEL\nAMAT\n1\n{m}\n{}\n", c.join("\n")),
            None => format!("{t}ZVEL\nZVEL\n"),
        });
    (
        deck(first.boxed()),
        proptest::option::of(deck(
            int(0, 9).prop_map(|n| format!("RRST\nrst_{n}\n")).boxed(),
        )),
    )
        .prop_map(|(a, b)| match b {
            Some(b) => format!("{a}// next deck\n{b}"),
            None => a,
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 160, ..ProptestConfig::default() })]

    /// parse(fmt(x)) == parse(x) for generated decks.
    #[test]
    fn generated_decks_round_trip(text in listing()) {
        assert_round_trip("gen.deck", &text);
    }

    /// No input makes the parser, the validator or fmt panic: mutated copies of the decks.
    #[test]
    fn mutated_decks_do_not_panic(seed in 0usize..3, cuts in proptest::collection::vec((any::<usize>(), 0usize..40, "[ -~\n]{0,12}"), 1..6)) {
        let base = [
            include_str!("../decks/shearbox.deck"),
            "4\nINIT\n1\n1 0.2 1\n1 1 0\n0 0 -9.8\n0.01 0.02 0.01 0.02\n0\n0 0 0.1 1\n2 2 2 1\nEHBK\n2\n0.5\nGENM\nFILE\n1\n1 1 1 0\n0 0\n0\nAMAT\n1\n1 1 1\n1 1 1\n1 1 1\n",
            "2\nRRST\nx\nGENB\nFILE\n1\n2 0 4 -1 4 0\n0 0 0\n0 0 0 1 0 0 0 1 0 0 0 1\n3 0 1 2\n3 0 1 3\n3 0 2 3\n3 1 2 3\n3 1 2 3\n3 0 2 3\n3 0 1 3\n3 0 1 2\n",
        ][seed];
        let mut t = base.as_bytes().to_vec();
        for (at, del, ins) in cuts {
            let at = at % (t.len() + 1);
            let end = (at + del).min(t.len());
            t.splice(at..end, ins.bytes());
        }
        let text = String::from_utf8_lossy(&t).into_owned();
        let src = SourceFile::new("m.deck", text);
        let c = registry::check(&src, &ParseOptions { dialect: Dialect::Auto });
        let _ = registry::fmt_listing(&c.listing);
        let _ = bloks3d::deck::render_all(&c.diags, &src, false);
    }
}

/// A deck saved with Windows line ends reads the same.
#[test]
fn crlf_line_ends_read_the_same() {
    let text = include_str!("../decks/shearbox.deck");
    let (a, da) = parse("shearbox.deck", text);
    let (b, db) = parse("shearbox.deck", &text.replace('\n', "\r\n"));
    assert!(da.is_empty() && db.is_empty(), "{da:?} {db:?}");
    assert!(a == b);
}
