//! Every deck command: a valid record in the original's layout (C source deck-format.md, thesis
//! appendix A) and a malformed one whose message names line, column, command and field. Also:
//! several errors in one run, dialects, refused commands, the shear-box listing, `check` exit codes.

use bloks3d::commands::registry::{self, Checked, ParseOptions};
use bloks3d::commands::{Dialect, abnd, amat, chng, cnfg, ehbk, genb, genm, init, mblk, runn};
use bloks3d::deck::{Severity, SourceFile};

const INIT2: &str = "INIT
2
1e8 0.25 26000
1e8 0.25 26000
2e6 1e6 0.5
2e6 1e6 0.5
2e6 1e6 0.5
0 0 -9.8
0.002 0.045 0.013 0.02
2
0.02 0
0.04 1
0.4 0 0.15 1
10 10 10 0.1
";

fn run(text: &str, dialect: Dialect) -> (SourceFile, Checked) {
    let src = SourceFile::new("t.deck", text);
    let c = registry::check(&src, &ParseOptions { dialect });
    (src, c)
}

/// Parses and validates; asserts no error; returns the check.
fn ok(text: &str) -> Checked {
    let (src, c) = run(text, Dialect::Auto);
    let errs: Vec<String> = c
        .diags
        .iter()
        .filter(|d| d.is_error())
        .map(|d| d.headline(&src))
        .collect();
    assert!(errs.is_empty(), "unexpected errors:\n{}", errs.join("\n"));
    c
}

/// Asserts an error at `line:col` whose message names `cmd` and `field`; returns its headline.
fn err_at(text: &str, dialect: Dialect, line: usize, col: usize, cmd: &str, field: &str) -> String {
    let (src, c) = run(text, dialect);
    let want = format!("t.deck:{line}:{col}: error: ");
    let all: Vec<String> = c.diags.iter().map(|d| d.headline(&src)).collect();
    let hit = c
        .diags
        .iter()
        .find(|d| d.is_error() && d.headline(&src).starts_with(&want));
    let Some(d) = hit else {
        panic!("no error at {line}:{col}; got:\n{}", all.join("\n"))
    };
    assert!(
        d.message.contains(cmd),
        "command {cmd} not named: {}",
        d.message
    );
    assert!(
        d.message.contains(field),
        "field {field} not named: {}",
        d.message
    );
    assert_eq!(d.command.as_deref(), Some(cmd));
    // The rendering carries the location, a snippet and a caret, and says the message once.
    let shown = d.render(&src, false);
    assert!(
        shown.contains(&format!("t.deck:{line}:{col}"))
            && shown.contains(" | ")
            && shown.contains('^'),
        "{shown}"
    );
    assert_eq!(shown.matches(d.message.as_str()).count(), 1, "{shown}");
    d.headline(&src)
}

fn first<T: bloks3d::commands::Command>(c: &Checked) -> &T {
    c.listing
        .stages
        .iter()
        .flat_map(|s| &s.commands)
        .find_map(|n| n.get::<T>())
        .expect("command present")
}

// ----- CNFG ---------------------------------------------------------------------------------

#[test]
fn cnfg_valid_and_malformed() {
    let c = ok(&format!(
        "2\nCNFG\n3\nMAXBLOCKNUM 1000\nCP_METHOD FCP\nPROBLEMDIMENSION 3D\n{INIT2}"
    ));
    let k = first::<cnfg::Cnfg>(&c);
    assert_eq!(k.cp_method(), Some(bloks3d::contact::CpMethod::Fcp));
    assert_eq!(k.two_d(), Some(false));
    err_at(
        "1\nCNFG\n1\nMAXBLOCKNUM lots\n",
        Dialect::Auto,
        4,
        13,
        "CNFG",
        "MAXBLOCKNUM",
    );
    let h = err_at(
        "1\nCNFG\n1\nMAXBLOKNUM 10\n",
        Dialect::Auto,
        4,
        1,
        "CNFG",
        "keyword",
    );
    assert!(h.contains("MAXBLOKNUM"));
}

// ----- INIT ---------------------------------------------------------------------------------

#[test]
fn init_valid_in_appendix_layout() {
    // Appendix A.2 layout: annotations after each contact record, comments between groups.
    let c = ok(
        "// njobs\n1\nINIT\n// n\n1\n97900000 0.25 30000\n2000000 1000000 0 (contact 1 to 1)\n0.0 0.0 -9.8\n0.002 0.04445 0.01334 0.02\n4\n0.01778 0\n0.02667 0.38\n0.03540 0.82\n0.04445 1\n0.4 0.0 0.15 3\n24 12 40 0.1\n",
    );
    let i = first::<init::Init>(&c);
    assert_eq!(i.materials[0].gamma.value, 30000.0);
    assert_eq!(i.contacts[0].kn.value, 2e6);
    assert_eq!(i.gradation.len(), 4);
    assert_eq!(i.cells[2].value, 40);
    assert_eq!(i.bsize.value, 0.1);
}

/// The example message: a contact table that ends early.
#[test]
fn init_short_contact_table() {
    let text =
        "2\nINIT\n3\n1 0.2 3\n1 0.2 3\n1 0.2 3\n1 1 0\n1 1 0\n1 1 0\n1 1 0\n2000000\nABND\n0\n";
    let h = err_at(text, Dialect::Auto, 12, 1, "INIT", "Ks");
    assert!(h.ends_with("INIT: contact record 5 of 6 (materials 2 and 1): expected a number for Ks, found 'ABND'"), "{h}");
}

#[test]
fn init_validation_gradation_and_friction() {
    let text = INIT2
        .replace("0.04 1\n", "0.01 0.9\n")
        .replace("2e6 1e6 0.5\n0 0", "2e6 1e6 30\n0 0");
    let (src, c) = run(&format!("1\n{text}"), Dialect::Auto);
    let msgs: Vec<String> = c.diags.iter().map(|d| d.headline(&src)).collect();
    let joined = msgs.join("\n");
    assert!(joined.contains("sizes must increase"), "{joined}");
    assert!(
        joined.contains("the last fraction passing must be 1"),
        "{joined}"
    );
    assert!(
        joined.contains("warning: INIT: tanphi: 30 looks like an angle in degrees"),
        "{joined}"
    );
}

// ----- RRST, WRST, ZVEL, RUNN ---------------------------------------------------------------

#[test]
fn rrst_wrst_zvel_runn_valid() {
    let c = ok("4\nRRST\nrst_100\nZVEL\nRUNN\n1000 100 100 500\nWRST\nsaved\n");
    let r = first::<runn::Runn>(&c);
    assert_eq!((r.ncycle.value, r.nrestart.value), (1000, 500));
    assert_eq!(c.summaries[0].cycles, 1000);
}

#[test]
fn rrst_malformed() {
    err_at("1\nRRST\n", Dialect::Auto, 2, 4, "RRST", "file");
}

#[test]
fn wrst_malformed() {
    err_at(
        &format!("2\n{INIT2}WRST\n"),
        Dialect::Auto,
        16,
        4,
        "WRST",
        "file",
    );
}

#[test]
fn zvel_before_init_is_reported() {
    err_at("1\nZVEL\n", Dialect::Auto, 2, 1, "ZVEL", "order");
}

#[test]
fn runn_malformed() {
    err_at(
        "2\nRRST\nr_1\nRUNN\n1000 100 abc 100\n",
        Dialect::Auto,
        5,
        10,
        "RUNN",
        "NPLOT",
    );
    err_at(
        "2\nRRST\nr_1\nRUNN\n1000 0 10 100\n",
        Dialect::Auto,
        5,
        6,
        "RUNN",
        "NPRINT",
    );
}

// ----- GENB ---------------------------------------------------------------------------------

const CUBE: &str = "2 0 8 -1 6 0
0.5 0.5 0.5
-0.05 -0.05 -0.05
0.05 -0.05 -0.05
0.05 0.05 -0.05
-0.05 0.05 -0.05
-0.05 -0.05 0.05
0.05 -0.05 0.05
0.05 0.05 0.05
-0.05 0.05 0.05
4 0 3 2 1
4 4 5 6 7
4 0 1 5 4
4 3 7 6 2
4 0 4 7 3
4 1 2 6 5
3 1 3 4
3 0 2 5
3 1 3 6
3 0 2 7
3 0 5 7
3 1 4 6
3 2 5 7
3 3 4 6
";

#[test]
fn genb_file_and_library_valid() {
    let c = ok(&format!(
        "3\n{INIT2}GENB\nFILE\n1\n{CUBE}GENB\nLIBRARY\n2\n1\n0.2 0.2 0.2\n0.3 0.3 0.3\n"
    ));
    let forms: Vec<&genb::Genb> = c.listing.stages[0]
        .commands
        .iter()
        .filter_map(|n| n.get::<genb::Genb>())
        .collect();
    match forms[0] {
        genb::Genb::File { blocks } => {
            assert_eq!(blocks[0].corners.len(), 8);
            assert_eq!(blocks[0].faces[5].len(), 4);
            assert_eq!(blocks[0].neighbours[7][2].value, 6);
        }
        _ => panic!("FILE form expected"),
    }
    assert!(matches!(forms[1], genb::Genb::Library { points, .. } if points.len() == 2));
    assert_eq!(c.summaries[0].blocks_generated, 3);
}

#[test]
fn genb_malformed() {
    // A LIBRARY point with its z missing: the next token is the command RUNN.
    err_at(
        &format!("3\n{INIT2}GENB\nLIBRARY\n2\n0\n0.2 0.2 0.2\n0.3 0.3\nRUNN\n10 10 10 10\n"),
        Dialect::Auto,
        22,
        1,
        "GENB",
        "z",
    );
    // A FILE face that names corner 9 of an 8-corner block (validation).
    let bad = CUBE.replace("4 1 2 6 5", "4 1 2 6 9");
    err_at(
        &format!("2\n{INIT2}GENB\nFILE\n1\n{bad}"),
        Dialect::Auto,
        34,
        9,
        "GENB",
        "corner index",
    );
    // A generation point outside the cell grid.
    err_at(
        &format!("2\n{INIT2}GENB\nLIBRARY\n1\n0\n0.2 0.2 7\n"),
        Dialect::Auto,
        20,
        9,
        "GENB",
        "generation point",
    );
}

// ----- GENM ---------------------------------------------------------------------------------

#[test]
fn genm_library_in_appendix_layout() {
    let c = ok(&format!(
        "2\n{INIT2}GENM\nLIBRARY\n1\n// 11\n11 1 1 0.0253 0 0 0\n0.54812 0.22272 0.15\n2 1 0 0 1 0 0 0 0 1 0 1 0 1 0 0 0\n"
    ));
    match first::<genm::Genm>(&c) {
        genm::Genm::Library(ms) => {
            assert_eq!(
                (ms[0].proto.value, ms[0].mtype.value, ms[0].mattype.value),
                (11, 1, 1)
            );
            assert_eq!(ms[0].bcs.len(), 2);
            assert_eq!(ms[0].bcs[1].node.value, 1);
            assert_eq!(ms[0].bcs[1].speed.as_ref().map(|s| s.value), Some(0.0));
        }
        other => panic!("{other:?}"),
    }
}

/// The scanned record `1 1 0.0253 0 0 0` is an error (a malformed number); with
/// `// bloks3d-numbers: scanf` it is read the way C scanf reads it: the integer field takes `0`
/// from `0.0253` and leaves `.0253` for the scale (with a warning).
#[test]
fn genm_scanned_record_reads_like_scanf() {
    let body = format!("2\n{INIT2}GENM\nLIBRARY\n1\n1 1 0.0253 0 0 0\n0.5 0.2 0.15\n0\n");
    let (_, strict) = run(&body, Dialect::Auto);
    assert!(strict.diags.iter().any(|d| d.is_error()
        && d.message.contains("malformed number")
        && d.message.contains("'0.0253'")));
    let (_, c) = run(&format!("// bloks3d-numbers: scanf\n{body}"), Dialect::Auto);
    match first::<genm::Genm>(&c) {
        genm::Genm::Library(ms) => {
            assert_eq!(
                (ms[0].proto.value, ms[0].mtype.value, ms[0].mattype.value),
                (1, 1, 0)
            );
            assert_eq!(ms[0].scale.value, 0.0253);
        }
        other => panic!("{other:?}"),
    }
    assert!(
        c.diags
            .iter()
            .any(|d| d.severity == Severity::Warning && d.message.contains("'0.0253'"))
    );
}

#[test]
fn genm_file_read_and_deferred() {
    // Slave corner counts known from GENB FILE: the destination entries are read.
    let slave = CUBE.replacen("2 0 8 -1 6 0", "2 0 8 0 6 0", 1);
    let c = ok(&format!(
        "3\n{INIT2}GENB\nFILE\n1\n{slave}GENM\nFILE\n1\n1 8 1 0\n0 0 1 2 3 4 5 6 7\n1\n2 0 -1 0 0 1 5.0\n"
    ));
    match first::<genm::Genm>(&c) {
        genm::Genm::File(genm::FileBody::Read(ms)) => {
            assert_eq!(ms[0].slaves[0].dest.len(), 8);
            assert_eq!(ms[0].bcs[0].speed, None); // constant force: no speed in GENM
        }
        other => panic!("{other:?}"),
    }
    // From GENB LIBRARY the corner count is the library's: kept unread, with a warning.
    let (_, c) = run(
        &format!(
            "4\n{INIT2}GENB\nLIBRARY\n1\n0\n0.5 0.5 0.5\nGENM\nFILE\n1\n1 4 1 0\n0 0 1 2 3\n0\nRUNN\n10 10 10 10\n"
        ),
        Dialect::Auto,
    );
    assert_eq!(c.errors(), 0);
    match first::<genm::Genm>(&c) {
        genm::Genm::File(body @ genm::FileBody::Deferred { lines, .. }) => {
            assert_eq!(lines.len(), 3);
            let ms = body.resolve(&|_| Some(4)).expect("resolves with nc = 4");
            assert_eq!(ms[0].slaves[0].dest.len(), 4);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn genm_malformed() {
    err_at(
        &format!(
            "2\n{INIT2}GENM\nLIBRARY\n1\n11 1 1 0.0253 0 0 0\n0.5 0.2 0.15\n1 1 0 0 1 0 0 zero\n"
        ),
        Dialect::Auto,
        21,
        15,
        "GENM",
        "value",
    );
    err_at(
        &format!("2\n{INIT2}GENM\nLIBRARY\n1\n11 3 1 0.0253 0 0 0\n0.5 0.2 0.15\n0\n"),
        Dialect::Auto,
        19,
        4,
        "GENM",
        "mtype",
    );
}

// ----- CHNG ---------------------------------------------------------------------------------

#[test]
fn chng_every_keyword() {
    let recs = [
        "TIMESTEP 0.1",
        "CONTACTPROP 1 0 2e6 1e6 0.6",
        "TOLERANCE 2",
        "CTDGRT 0.3",
        "GLDGRT 0.1",
        "GRAVITY 0 0 9.8",
        "EDISSIPATION 2",
        "MATERIALTYPE BOUNDARY 0 0 1",
    ];
    let mut text = format!("{}\n{INIT2}ABND\n1\n0 0 0 0.1 0 0 1 0\n", recs.len() + 2);
    for r in recs {
        text.push_str(&format!("CHNG\n{r}\n"));
    }
    let c = ok(&text);
    let got: Vec<&chng::Chng> = c.listing.stages[0]
        .commands
        .iter()
        .filter_map(|n| n.get::<chng::Chng>())
        .collect();
    assert_eq!(got.len(), 8);
    assert!(
        matches!(got[1], chng::Chng::ContactProp { i, tan_phi, .. } if i.value == 1 && tan_phi.value == 0.6)
    );
    assert!(matches!(got[7], chng::Chng::MaterialType { boundary: true, m, .. } if m.value == 1));
}

#[test]
fn chng_unknown_keyword_is_ignored_with_a_warning() {
    let (src, c) = run(&format!("2\n{INIT2}CHNG\ngravity 0 0 9.8\n"), Dialect::Auto);
    assert_eq!(c.errors(), 0);
    assert!(matches!(first::<chng::Chng>(&c), chng::Chng::Ignored(_)));
    let w = c
        .diags
        .iter()
        .find(|d| d.severity == Severity::Warning)
        .map(|d| d.headline(&src))
        .unwrap_or_default();
    assert!(
        w.starts_with("t.deck:17:1: warning: CHNG: keyword line: unknown keyword 'gravity'")
            && w.contains("GRAVITY"),
        "{w}"
    );
}

#[test]
fn chng_malformed() {
    err_at(
        &format!("2\n{INIT2}CHNG\nGRAVITY 0 0 up\n"),
        Dialect::Auto,
        17,
        13,
        "CHNG",
        "gz",
    );
    // The keyword on CHNG's own line is discarded by the original; the next line is a command.
    err_at(
        &format!("3\n{INIT2}CHNG GRAVITY 0 0 9.8\nRUNN\n1 1 1 1\n"),
        Dialect::Auto,
        17,
        1,
        "CHNG",
        "keyword",
    );
}

// ----- ABND, EBND, MBND ---------------------------------------------------------------------

#[test]
fn abnd_appendix_layout_and_bcs() {
    let c = ok(&format!(
        "2\n{INIT2}ABND\n2\n1\n0.9 0.9 0.05\n0.0 0.0 1.0\n0\n0 0.5 0.5 0.9 0 0 -1 2\n0 0 0 -1 0.01 0.001\n1 0 0 -1 0.002 5 0.5\n"
    ));
    let a = first::<abnd::Abnd>(&c);
    assert_eq!(a.boundaries.len(), 2);
    assert_eq!(a.boundaries[0].mattype.value, 1);
    assert_eq!(
        a.boundaries[1].bcs[1].duration.as_ref().map(|d| d.value),
        Some(0.5)
    );
}

#[test]
fn abnd_malformed() {
    err_at(
        &format!("2\n{INIT2}ABND\n1\n1\n0.9 0.9 0.05\n0.0 zero 1.0\n0\n"),
        Dialect::Auto,
        20,
        5,
        "ABND",
        "ny",
    );
    err_at(
        &format!("2\n{INIT2}ABND\n1\n1 0 0 0 0 0 0 0\n"),
        Dialect::Auto,
        18,
        9,
        "ABND",
        "normal",
    );
}

#[test]
fn ebnd_valid_and_malformed() {
    ok(&format!(
        "3\n{INIT2}ABND\n2\n0 0 0 0.1 0 0 1 0\n0 0 0 0.9 0 0 -1 0\nEBND\n1\n1\n"
    ));
    err_at(
        &format!("3\n{INIT2}ABND\n1\n0 0 0 0.1 0 0 1 0\nEBND\n1\n3\n"),
        Dialect::Auto,
        21,
        1,
        "EBND",
        "boundary",
    );
    err_at(
        &format!("3\n{INIT2}ABND\n1\n0 0 0 0.1 0 0 1 0\nEBND\n1\nlast\n"),
        Dialect::Auto,
        21,
        1,
        "EBND",
        "boundary",
    );
}

#[test]
fn mbnd_valid_and_malformed() {
    ok(&format!(
        "3\n{INIT2}ABND\n1\n0 0 0 0.1 0 0 1 0\nMBND\n1\n0 2\n0 0 0 1 0.01 0.001\n1 0 0 1 0.001 10 0.3\n"
    ));
    err_at(
        &format!("3\n{INIT2}ABND\n1\n0 0 0 0.1 0 0 1 0\nMBND\n1\n0 1\n0 0 0 1 0.01 fast\n"),
        Dialect::Auto,
        22,
        14,
        "MBND",
        "speed",
    );
}

// ----- MBLK, CBLK, AMAT, AFRC ---------------------------------------------------------------

#[test]
fn mblk_valid_and_malformed() {
    let c = ok(&format!(
        "4\n{INIT2}GENB\nLIBRARY\n2\n0\n0.2 0.2 0.2\n0.3 0.3 0.3\nGENM\nLIBRARY\n1\n0 1 0 1 0 0 0\n0.5 0.5 0.5\n0\nMBLK\n2\n0 1 -1\n1 0 1 1 0 2 0 0 1 0.01 0.001\n"
    ));
    let m = first::<mblk::Mblk>(&c);
    assert!(matches!(&m.entries[0], mblk::MblkEntry::Delete { block, .. } if block.value == 1));
    assert!(
        matches!(&m.entries[1], mblk::MblkEntry::Master { bcs, .. } if bcs[0].speed.as_ref().is_some_and(|s| s.value == 0.001))
    );
    err_at(
        &format!("3\n{INIT2}GENB\nLIBRARY\n1\n0\n0.2 0.2 0.2\nMBLK\n1\n0 0 5\n"),
        Dialect::Auto,
        23,
        5,
        "MBLK",
        "bctype",
    );
}

#[test]
fn cblk_valid_and_malformed() {
    let c = ok(&format!(
        "3\n{INIT2}GENB\nLIBRARY\n2\n0\n0.2 0.2 0.2\n0.3 0.3 0.3\nCBLK\n0 1 0 0 0.5\n"
    ));
    assert_eq!(c.summaries[0].blocks_after, Some(4));
    err_at(
        &format!("3\n{INIT2}GENB\nLIBRARY\n2\n0\n0.2 0.2 0.2\n0.3 0.3 0.3\nCBLK\n0 71 0 0 1\n"),
        Dialect::Auto,
        23,
        3,
        "CBLK",
        "n2",
    );
    err_at(
        &format!("3\n{INIT2}GENB\nLIBRARY\n1\n0\n0.2 0.2 0.2\nCBLK\n0 0 0 0\nRUNN\n1 1 1 1\n"),
        Dialect::Auto,
        23,
        1,
        "CBLK",
        "dz",
    );
}

#[test]
fn amat_valid_with_known_and_inferred_nmat() {
    // NMAT = 2 from INIT: new material 2 pairs with 0, 1, 2.
    let c = ok(&format!(
        "2\n{INIT2}AMAT\n1\n1e8 0.3 20000\n1e6 1e6 0.1\n1e6 1e6 0.1\n1e6 1e6 0.1\n"
    ));
    let a = first::<amat::Amat>(&c);
    assert_eq!((a.first.value, a.contacts.len()), (2, 3));
    assert_eq!(c.summaries[0].materials, Some(3));
    // After RRST of a foreign file, NMAT comes from the record count (6 records: NMAT = 5).
    let (_, c) = run(
        "3\nRRST\nforeign\nAMAT\n1\n1 0.3 1\n1 1 0\n1 1 0\n1 1 0\n1 1 0\n1 1 0\n1 1 0\nZVEL\n",
        Dialect::Auto,
    );
    assert_eq!(c.errors(), 0);
    assert_eq!(first::<amat::Amat>(&c).first.value, 5);
}

#[test]
fn amat_malformed() {
    err_at(
        &format!("2\n{INIT2}AMAT\n1\n1e8 0.3 20000\n1e6 1e6 0.1\n1e6 1e6\nRUNN\n"),
        Dialect::Auto,
        21,
        1,
        "AMAT",
        "tanphi",
    );
}

#[test]
fn afrc_valid_and_malformed() {
    ok(&format!(
        "3\n{INIT2}GENB\nLIBRARY\n1\n0\n0.2 0.2 0.2\nAFRC\n0 100 MOMENT 0 0 1.5\n"
    ));
    let h = err_at(
        &format!("3\n{INIT2}GENB\nLIBRARY\n1\n0\n0.2 0.2 0.2\nAFRC\n0 100 FORSE 0 0 1.5\n"),
        Dialect::Auto,
        22,
        7,
        "AFRC",
        "kind",
    );
    assert!(h.contains("FORSE"));
}

// ----- EHBK and the dialects ----------------------------------------------------------------

#[test]
fn ehbk_2005_and_later_forms() {
    // 2005 form: the height only.
    let c = ok(&format!("3\n{INIT2}EHBK\n0.8\nRUNN\n1 1 1 1\n"));
    assert_eq!(first::<ehbk::Ehbk>(&c).dir, None);
    // Later form, detected in auto mode with a warning.
    let (_, c) = run(
        &format!("3\n{INIT2}EHBK\n2\n0.8\nRUNN\n1 1 1 1\n"),
        Dialect::Auto,
    );
    assert_eq!(c.errors(), 0);
    let e = first::<ehbk::Ehbk>(&c);
    assert_eq!(
        (e.dir.as_ref().map(|d| d.value), e.height.value),
        (Some(2), 0.8)
    );
    assert!(
        c.diags
            .iter()
            .any(|d| d.severity == Severity::Warning && d.message.contains("later (2017) form"))
    );
    // The same text in the 2005 dialect: `0.8` is not a command.
    let h = err_at(
        &format!("3\n{INIT2}EHBK\n2\n0.8\nRUNN\n1 1 1 1\n"),
        Dialect::V2005,
        18,
        1,
        "EHBK",
        "command",
    );
    assert!(h.contains("found the number '0.8'"), "{h}");
}

/// As the last command of a stage, `EHBK / 2 / <next job count>` fits both forms: auto reads the
/// 2005 form and warns; the dialect flag decides.
#[test]
fn ehbk_ambiguous_text() {
    let text = format!("2\n{INIT2}EHBK\n2\n3\nRRST\nrst_0\nZVEL\nZVEL\n");
    let (_, c) = run(&text, Dialect::Auto);
    assert_eq!(first::<ehbk::Ehbk>(&c).dir, None);
    assert!(c.diags.iter().any(|d| d.message.contains("fits both")));
    let (_, c) = run(&text, Dialect::V2017);
    assert_eq!(
        first::<ehbk::Ehbk>(&c).dir.as_ref().map(|d| d.value),
        Some(2)
    );
}

#[test]
fn ehbk_malformed() {
    err_at(
        &format!("2\n{INIT2}EHBK\nhigh\n"),
        Dialect::Auto,
        17,
        1,
        "EHBK",
        "height",
    );
    err_at(
        &format!("3\n{INIT2}EHBK\n5\n0.8\nRUNN\n1 1 1 1\n"),
        Dialect::V2017,
        17,
        1,
        "EHBK",
        "dir",
    );
}

// ----- SKCT ---------------------------------------------------------------------------------

#[test]
fn skct_valid_and_malformed() {
    ok(&format!("3\n{INIT2}SKCT\n2\n0 1\n1 1\nRUNN\n1 1 1 1\n"));
    err_at(
        &format!("2\n{INIT2}SKCT\n1\n0 2\n"),
        Dialect::Auto,
        18,
        3,
        "SKCT",
        "matB",
    );
    err_at(
        &format!("2\n{INIT2}SKCT\n1\n0 one\n"),
        Dialect::Auto,
        18,
        3,
        "SKCT",
        "matB",
    );
}

// ----- later (liwei) commands ---------------------------------------------------------------

#[test]
fn later_commands_valid() {
    let c = ok(&format!(
        "9\n{INIT2}GENB\nLIBRARY\n2\n0\n0.2 0.2 0.2\n0.3 0.3 0.3\nGENM\nLIBRARY\n1\n0 1 0 1 0 0 0\n0.5 0.5 0.5\n0\nEBKR\n0 1 0 1 0.5 1\nCMBC\n1\n0 1 1 0 2 0 0 1 0.01 0.001\nOTPC\ncentroids.txt\nOTSC\n1\nvect.txt\nAFDM\n1\n0 10 0 0 -5\nAHFDM\n1\n1 0 10 5 2 0 0 -1\n"
    ));
    let names: Vec<&str> = c.listing.stages[0]
        .commands
        .iter()
        .map(|n| n.name())
        .collect();
    assert_eq!(
        names,
        [
            "INIT", "GENB", "GENM", "EBKR", "CMBC", "OTPC", "OTSC", "AFDM", "AHFDM"
        ]
    );
}

#[test]
fn later_commands_malformed() {
    let base = format!("{INIT2}GENB\nLIBRARY\n2\n0\n0.2 0.2 0.2\n0.3 0.3 0.3\n");
    err_at(
        &format!("3\n{base}EBKR\n0 1 0 1 0.5\nZVEL\n"),
        Dialect::Auto,
        24,
        1,
        "EBKR",
        "zmax",
    );
    err_at(
        &format!("3\n{base}EBKR\n1 0 0 1 0 1\n"),
        Dialect::Auto,
        23,
        3,
        "EBKR",
        "xmax",
    );
    err_at(
        &format!("3\n{base}CMBC\n1\n0 1 1 0 2 0 0 1 0.01\nZVEL\n"),
        Dialect::Auto,
        25,
        1,
        "CMBC",
        "speed",
    );
    err_at(
        &format!("3\n{base}OTPC\n"),
        Dialect::Auto,
        22,
        4,
        "OTPC",
        "file",
    );
    err_at(
        &format!("3\n{base}OTSC\nfirst\nvect.txt\n"),
        Dialect::Auto,
        23,
        1,
        "OTSC",
        "block",
    );
    err_at(
        &format!("3\n{base}AFDM\n1\n0 10 0 0\nZVEL\n"),
        Dialect::Auto,
        25,
        1,
        "AFDM",
        "fz",
    );
    err_at(
        &format!("3\n{base}AHFDM\n1\n1 0 10 5 x 0 0 -1\n"),
        Dialect::Auto,
        24,
        10,
        "AHFDM",
        "f",
    );
}

#[test]
fn later_commands_unknown_in_2005_dialect() {
    err_at(
        &format!("2\n{INIT2}EBKR\n0 1 0 1 0 1\n"),
        Dialect::V2005,
        16,
        1,
        "EBKR",
        "2005",
    );
}

#[test]
fn refused_commands_are_reported_not_skipped() {
    for name in ["MBLKD", "RUNSTATIC", "RUNDYNAMIC", "APIDCF", "ACPM", "WSNG"] {
        let text = format!("3\n{INIT2}{name}\n0.1 2\nRUNN\nbad\n");
        let (src, c) = run(&text, Dialect::Auto);
        let heads: Vec<String> = c
            .diags
            .iter()
            .filter(|d| d.is_error())
            .map(|d| d.headline(&src))
            .collect();
        assert!(
            heads[0].starts_with(&format!("t.deck:16:1: error: {name}: refused:")),
            "{heads:?}"
        );
        // Recovery: the RUNN after it is read (and its own error reported).
        assert!(
            heads
                .iter()
                .any(|h| h.starts_with("t.deck:19:1: error: RUNN")),
            "{heads:?}"
        );
    }
}

// ----- deck level ---------------------------------------------------------------------------

#[test]
fn unknown_command_suggests_nearest() {
    let (src, c) = run(&format!("2\n{INIT2}RUNM\n10 10 10 10\n"), Dialect::Auto);
    let d = c.diags.iter().find(|d| d.is_error()).expect("an error");
    assert_eq!(
        d.headline(&src),
        "t.deck:16:1: error: unknown command 'RUNM'"
    );
    assert_eq!(d.help.as_deref(), Some("did you mean 'RUNN'?"));
}

/// Three independent errors (a bad field, an unknown command, a validation error) are all
/// reported by one check.
#[test]
fn three_independent_errors_in_one_run() {
    let text = format!(
        "4\n{}RUNM\n10 10 10 10\nABND\n1\n0 0 0 0.1 0 0 1 0\nRUNN\n100 0 100 100\n",
        INIT2.replace("0.4 0 0.15 1", "0.4 zero 0.15 1")
    );
    let (src, c) = run(&text, Dialect::Auto);
    let errs: Vec<String> = c
        .diags
        .iter()
        .filter(|d| d.is_error())
        .map(|d| d.headline(&src))
        .collect();
    assert_eq!(errs.len(), 3, "{errs:#?}");
    assert!(
        errs[0].starts_with(
            "t.deck:14:5: error: INIT: damping: expected a number for GLDGRT, found 'zero'"
        ),
        "{errs:#?}"
    );
    assert!(
        errs[1].starts_with("t.deck:16:1: error: unknown command 'RUNM'"),
        "{errs:#?}"
    );
    assert!(
        errs[2].starts_with("t.deck:22:5: error: RUNN: NPRINT: must be positive"),
        "{errs:#?}"
    );
}

#[test]
fn job_count_errors() {
    let (src, c) = run(&format!("3\n{INIT2}ZVEL\n"), Dialect::Auto);
    let e: Vec<String> = c
        .diags
        .iter()
        .filter(|d| d.is_error())
        .map(|d| d.headline(&src))
        .collect();
    assert_eq!(
        e,
        ["t.deck:1:1: error: the job count says 3 commands, but the deck ends after 2"]
    );
    let (src, c) = run(INIT2, Dialect::Auto);
    assert!(
        c.diags[0]
            .headline(&src)
            .starts_with("t.deck:1:1: error: expected the job count")
    );
    // Extra commands after the count: ignored like the original, with a warning.
    let (_, c) = run(&format!("1\n{INIT2}ZVEL\n"), Dialect::Auto);
    assert_eq!(c.errors(), 0);
    assert!(
        c.diags
            .iter()
            .any(|d| d.message.contains("used up its job count"))
    );
}

#[test]
fn lower_case_command_is_read_with_a_warning() {
    let (_, c) = run(&format!("2\n{INIT2}zvel\n"), Dialect::Auto);
    assert_eq!(c.errors(), 0);
    assert!(
        c.diags
            .iter()
            .any(|d| d.message.contains("command written 'zvel'"))
    );
}

/// Appendix A.2 as one file: every stage, with the restart base the appendix implies.
#[test]
fn shearbox_stages_and_restart_bases() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/decks/shearbox.deck"))
        .expect("deck");
    let c = ok(&text);
    let bases: Vec<&str> = c
        .summaries
        .iter()
        .map(|s| s.restart_base.as_str())
        .collect();
    assert_eq!(
        bases,
        [
            "rsts7a", "rsts7b", "rsts7d", "rsts7dd", "rsts7dd4", "rsts8a", "rsts8b", "rsts8c", "t"
        ]
    );
    // The bloks3d stages that finish the test (issue 4): copies, box, fill, trim and load, shear.
    assert_eq!(
        c.summaries[5].commands,
        ["RRST", "CBLK", "CBLK", "CBLK", "CBLK", "CBLK", "GENM"]
    );
    assert_eq!(c.summaries[5].blocks_generated, 5 * 288);
    assert_eq!(
        c.summaries[7].commands,
        [
            "RRST", "SKCT", "CHNG", "EBND", "EHBK", "CHNG", "CHNG", "CHNG", "GENM", "RUNN"
        ]
    );
    assert_eq!(c.summaries[8].commands, ["RRST", "SKCT", "MBLK", "RUNN"]);
    assert_eq!(c.summaries[0].blocks_generated, 72);
    assert_eq!(c.summaries[2].blocks_after, Some(288));
    assert_eq!(c.summaries[0].commands, ["INIT", "ABND", "GENB", "RUNN"]);
    assert_eq!(c.summaries[3].cycles, 100_000);
    match first::<genb::Genb>(&c) {
        genb::Genb::Library { points, .. } => {
            assert_eq!(points.len(), 72);
            assert_eq!(
                points[71].iter().map(|p| p.value).collect::<Vec<_>>(),
                [0.65, 0.25, 1.8]
            );
        }
        _ => panic!("GENB LIBRARY expected"),
    }
}

#[test]
fn perf_drop1000_parses() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/decks/perf-drop1000.deck"
    ))
    .expect("deck");
    let c = ok(&text);
    assert_eq!(c.summaries[0].blocks_generated, 1000);
    assert_eq!(c.summaries[0].cycles, 60_000);
}

/// `bloks3d check`: exit 0 valid, 1 invalid, 2 unreadable; one summary line per stage.
#[test]
fn check_exit_codes() {
    let exe = env!("CARGO_BIN_EXE_bloks3d");
    let deck = concat!(env!("CARGO_MANIFEST_DIR"), "/decks/shearbox.deck");
    let out = std::process::Command::new(exe)
        .args(["check", deck])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(0));
    let stdout = String::from_utf8_lossy(&out.stdout);
    for b in [
        "run rsts7a ",
        "run rsts7b ",
        "run rsts7d ",
        "run rsts7dd ",
        "run rsts7dd4 ",
    ] {
        assert!(stdout.contains(b), "{b} missing in\n{stdout}");
    }
    let dir = tempfile::tempdir().expect("tempdir");
    let bad = dir.path().join("bad.deck");
    std::fs::write(&bad, "1\nRUNM\n").expect("write");
    let out = std::process::Command::new(exe)
        .args(["check", bad.to_str().unwrap_or("")])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&out.stderr)
            .contains("bad.deck:2:1: error: unknown command 'RUNM'")
    );
    let missing = dir.path().join("missing.deck");
    let out = std::process::Command::new(exe)
        .args(["check", missing.to_str().unwrap_or("")])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
}

/// A deferred GENM FILE body ends before the next deck's job count.
#[test]
fn genm_deferred_body_stops_at_next_deck() {
    let text = format!(
        "3\n{INIT2}GENB\nLIBRARY\n1\n0\n0.5 0.5 0.5\nGENM\nFILE\n1\n1 4 1 0\n0 0 1 2 3\n0\n2\nRRST\nrst_0\nZVEL\n"
    );
    let c = ok(&text);
    assert_eq!(c.listing.stages.len(), 2);
    assert_eq!(c.summaries[1].commands, ["RRST", "ZVEL"]);
    assert_eq!(c.summaries[0].restart_base, "rst");
}

/// An RRST that names a restart the previous stage does not write is reported.
#[test]
fn rrst_of_a_restart_the_previous_stage_does_not_write() {
    let text = format!("2\n{INIT2}RUNN\n1000 1000 1000 500\n1\nRRST\nrun_700\n");
    let (src, c) = run(&text, Dialect::Auto);
    let w: Vec<String> = c.diags.iter().map(|d| d.headline(&src)).collect();
    assert_eq!(c.errors(), 0);
    assert!(w.iter().any(|h| h.starts_with("t.deck:20:1: warning: RRST: file: the previous stage does not write 'run_700': it writes run_500, run_1000")), "{w:#?}");
}

// ----- extension master BCs (bctype 10 servo, 11 pulse, 12 table, 13 pressure, 14 tilt; docs/loading.md) ----------

/// A deck with one library master, then `MBLK` giving master 0 the BC lines `bcs`.
fn ext_bc_deck(bcs: &[&str]) -> String {
    format!(
        "4\n{INIT2}GENB\nLIBRARY\n2\n0\n0.2 0.2 0.2\n0.3 0.3 0.3\nGENM\nLIBRARY\n1\n0 1 0 1 0 0 0\n0.5 0.5 0.5\n0\nMBLK\n1\n1 0 {}\n{}\n",
        bcs.len(),
        bcs.join("\n")
    )
}

/// The 1-based line of `deck` that starts with `prefix`.
fn line_of(deck: &str, prefix: &str) -> usize {
    deck.lines().position(|l| l.starts_with(prefix)).unwrap() + 1
}

#[test]
fn extension_bcs_valid_with_typed_fields() {
    use bloks3d::commands::bc::ExtBc;
    let deck = ext_bc_deck(&[
        "10 1 2 0 0 -1 158000 0 0.05 0.09",
        "10 0 -1 0 0 -1 3e4 -0.3 0.02",
        "11 0 2 0 0 -1 500 1 0.5 2",
        "12 1 0 1 0 0 0.001 hist.csv",
        "1 0 0 1 0 0 0 0",
        "13 1 2 0 0 -1 158000 0.5 0.09",
        "14 0 -1 0 0 1",
    ]);
    let c = ok(&deck);
    let m = first::<mblk::Mblk>(&c);
    let mblk::MblkEntry::Master { bcs, .. } = &m.entries[0] else {
        panic!("{:?}", m.entries[0])
    };
    assert_eq!(bcs.len(), 7);
    // bctype 14 (tilt) has no value: nothing follows the direction.
    assert!(matches!(&bcs[6].ext, Some(ExtBc::Tilt)) && bcs[6].value.value == 0.0);
    assert!(
        matches!(&bcs[5].ext, Some(ExtBc::Pressure { vmax, area: Some(a) }) if vmax.value == 0.5 && a.value == 0.09)
    );
    assert_eq!(bcs[0].value.value, 158000.0);
    assert!(
        matches!(&bcs[0].ext, Some(ExtBc::Servo { gain, vmax, area: Some(a) }) if gain.value == 0.0 && vmax.value == 0.05 && a.value == 0.09)
    );
    assert!(
        matches!(&bcs[1].ext, Some(ExtBc::Servo { gain, area: None, .. }) if gain.value == -0.3)
    );
    assert!(
        matches!(&bcs[2].ext, Some(ExtBc::Pulse { frequency, rest, duration }) if frequency.value == 1.0 && rest.value == 0.5 && duration.value == 2.0)
    );
    assert!(matches!(&bcs[3].ext, Some(ExtBc::Table { file }) if file.value == "hist.csv"));
    assert_eq!(bcs[3].value.value, 0.001);
    // Extensions fill no legacy speed/duration; a legacy record has no extension fields.
    assert!(
        bcs[..4]
            .iter()
            .all(|b| b.speed.is_none() && b.duration.is_none())
    );
    assert!(bcs[4].ext.is_none() && bcs[4].speed.as_ref().is_some_and(|s| s.value == 0.0));
    // The FILE span points at the word itself.
    let Some(ExtBc::Table { file }) = &bcs[3].ext else {
        unreachable!()
    };
    assert_eq!(&deck[file.span.start..file.span.end], "hist.csv");
}

#[test]
fn extension_bcs_malformed() {
    // (record, index of the offending token, field named).
    let cases: [(&str, usize, &str); 15] = [
        ("10 1 2 0 0 -1 158000 0 0.05 zero", 9, "area"),
        ("10 1 2 0 0 -1 158000 0 0.05 -0.09", 9, "area"),
        ("10 0 2 0 0 -1 1000 0 0", 8, "vmax"),
        ("10 2 2 0 0 -1 1000 0 0.05", 1, "ftype"),
        ("11 0 2 0 0 -1 500 0 0.5 2", 7, "frequency"),
        ("11 0 2 0 0 -1 500 1 -0.5 2", 8, "rest"),
        ("11 1 2 0 0 -1 500 1 0.5 0", 9, "duration"),
        ("15 0 2 0 0 -1 500 1", 0, "bctype"),
        ("14 1 -1 0 0 1", 1, "ftype"),
        ("14 0 2 0 0 1", 2, "node"),
        ("13 1 2 0 0 -1 158000 0.5 0", 8, "area"),
        ("13 0 2 0 0 -1 1000 0", 7, "vmax"),
        ("13 0 -1 0 0 -1 1000 0.5", 2, "node"),
        ("13 0 2 0 0 -1 -5 0.5", 6, "target"),
        ("12 1 2 0 0 0 1 hist.csv", 3, "direction"),
    ];
    for (bc, tok, field) in cases {
        let d = ext_bc_deck(&[bc]);
        let line = line_of(&d, bc);
        let col = 1 + bc.split(' ').take(tok).map(|t| t.len() + 1).sum::<usize>();
        let h = err_at(&d, Dialect::Auto, line, col, "MBLK", field);
        eprintln!("{h}");
    }
    // A table record without its FILE word at the end of the deck (reported at the end of the
    // last token).
    let bc = "12 0 2 0 0 -1 2.5";
    let d = ext_bc_deck(&[bc]);
    let h = err_at(&d, Dialect::Auto, line_of(&d, bc), bc.len(), "MBLK", "FILE");
    eprintln!("{h}");
}

/// The model extensions [b] (docs/mechanisms.md): `n`, then `mat1 mat2 values` per line; the
/// records read back typed, `fmt` writes them back, and each bad value is an error naming the
/// line, column, command and field.
#[test]
fn mechanism_commands_valid_and_malformed() {
    use bloks3d::commands::{hrtz, plst, wear};
    let deck = |cmd: &str| format!("2\n{INIT2}{cmd}");
    let c = ok(&deck("HRTZ\n2\n0 0 0.02\n1 0 0 // auto\n"));
    let n = c.listing.stages[0].commands[1]
        .get::<hrtz::Hrtz>()
        .expect("HRTZ");
    assert_eq!(n.records.len(), 2);
    assert_eq!((n.records[0].mat1.value, n.records[0].v(0)), (0, 0.02));
    let c = ok(&deck("WEAR\n1\n1 1 0.3 0.05\n"));
    let n = c.listing.stages[0].commands[1]
        .get::<wear::Wear>()
        .expect("WEAR");
    assert_eq!((n.records[0].v(0), n.records[0].v(1)), (0.3, 0.05));
    let c = ok(&deck("PLST\n1\n0 1 2.5\n"));
    let n = c.listing.stages[0].commands[1]
        .get::<plst::Plst>()
        .expect("PLST");
    assert_eq!(n.records[0].v(0), 2.5);
    let text = registry::fmt_listing(&c.listing);
    assert!(
        text.contains("PLST\n") && text.contains("\n0 1 2.5\n"),
        "{text}"
    );
    // Errors: file:line:column, command, field.
    err_at(
        &deck("HRTZ\n1\n0 0 -1\n"),
        Dialect::Auto,
        18,
        5,
        "HRTZ",
        "radius",
    );
    err_at(
        &deck("HRTZ\n1\n0 2 0\n"),
        Dialect::Auto,
        18,
        3,
        "HRTZ",
        "mat2",
    );
    err_at(
        &deck("WEAR\n1\n0 0 -0.1 1\n"),
        Dialect::Auto,
        18,
        5,
        "WEAR",
        "tanphi_r",
    );
    err_at(
        &deck("WEAR\n1\n0 0 0.3 0\n"),
        Dialect::Auto,
        18,
        9,
        "WEAR",
        "w0",
    );
    err_at(
        &deck("PLST\n1\n0 0 0.5\n"),
        Dialect::Auto,
        18,
        5,
        "PLST",
        "k_ratio",
    );
    err_at(
        &deck("PLST\n1\n0 0 nan\n"),
        Dialect::Auto,
        18,
        5,
        "PLST",
        "k_ratio",
    );
    err_at(
        &deck("PLST\n1\n0 0\n"),
        Dialect::Auto,
        18,
        3,
        "PLST",
        "k_ratio",
    );
    let two = format!("3\n{INIT2}HRTZ\n1\n0 1 0\nPLST\n1\n1 0 2\n");
    err_at(&two, Dialect::Auto, 21, 1, "PLST", "mat1 mat2");
}

// ----- DTBK (bloks3d extension) -------------------------------------------------------------

/// DTBK reads `SAFETY NPOINTS` on its own line; SAFETY outside (0, 1], NPOINTS below 1 and a
/// DTBK before any block are errors naming the field, with line and column (deck-format.md).
#[test]
fn dtbk_valid_and_malformed() {
    let base = format!("{INIT2}GENB\nLIBRARY\n2\n0\n0.2 0.2 0.2\n0.3 0.3 0.3\n");
    let c = ok(&format!("3\n{base}DTBK\n0.5 2\n"));
    let d: &bloks3d::commands::dtbk::Dtbk = first(&c);
    assert_eq!((d.safety.value, d.points.value), (0.5, 2.0));
    err_at(
        &format!("3\n{base}DTBK\n1.5 2\n"),
        Dialect::Auto,
        23,
        1,
        "DTBK",
        "SAFETY",
    );
    err_at(
        &format!("3\n{base}DTBK\n0.5 0.5\n"),
        Dialect::Auto,
        23,
        5,
        "DTBK",
        "NPOINTS",
    );
    err_at(
        &format!("3\n{base}DTBK\n0.5\nZVEL\n"),
        Dialect::Auto,
        24,
        1,
        "DTBK",
        "NPOINTS",
    );
    let h = err_at(
        &format!("2\n{INIT2}DTBK\n0.5 2\n"),
        Dialect::Auto,
        16,
        1,
        "DTBK",
        "order",
    );
    assert!(h.contains("before any block"), "{h}");
}

/// PBND: `IAXIS LO HI` (deck-format.md PBND); IAXIS 1–3, HI ≥ LO (equal switches it off),
/// each error at the field's line and column.
#[test]
fn pbnd_valid_and_malformed() {
    let c = ok(&format!("2\n{INIT2}PBND\n1 0.28 0.52\n"));
    let p: &bloks3d::commands::pbnd::Pbnd = first(&c);
    assert_eq!((p.axis.value, p.lo.value, p.hi.value), (1, 0.28, 0.52));
    let off = ok(&format!("2\n{INIT2}PBND\n3 0.5 0.5\n"));
    let p: &bloks3d::commands::pbnd::Pbnd = first(&off);
    assert_eq!(p.axis.value, 3);
    err_at(
        &format!("2\n{INIT2}PBND\n4 0 1\n"),
        Dialect::Auto,
        17,
        1,
        "PBND",
        "IAXIS",
    );
    err_at(
        &format!("2\n{INIT2}PBND\n1 0.5 0.2\n"),
        Dialect::Auto,
        17,
        7,
        "PBND",
        "HI",
    );
    err_at(
        &format!("2\n{INIT2}PBND\n1 0.5\nZVEL\n"),
        Dialect::Auto,
        18,
        1,
        "PBND",
        "HI",
    );
    err_at(
        &format!("2\n{INIT2}PBND\nx 0 1\n"),
        Dialect::Auto,
        17,
        1,
        "PBND",
        "IAXIS",
    );
}

/// CPTD: `MODE` (deck-format.md CPTD), 0 or 1, after INIT; a bad or missing MODE is an error at
/// the field's line and column.
#[test]
fn cptd_valid_and_malformed() {
    for m in [0, 1] {
        let c = ok(&format!("2\n{INIT2}CPTD\n{m}\n"));
        let p: &bloks3d::commands::cptd::Cptd = first(&c);
        assert_eq!(p.mode.value, m);
    }
    err_at(
        &format!("2\n{INIT2}CPTD\n2\n"),
        Dialect::Auto,
        17,
        1,
        "CPTD",
        "MODE",
    );
    err_at(
        &format!("2\n{INIT2}CPTD\non\n"),
        Dialect::Auto,
        17,
        1,
        "CPTD",
        "MODE",
    );
    let h = err_at("1\nCPTD\n1\n", Dialect::Auto, 2, 1, "CPTD", "order");
    assert!(h.contains("before INIT"), "{h}");
}

/// VOLC: `MODE` (deck-format.md VOLC), 0 or 1, after INIT; a bad or missing MODE is an error at
/// the field's line and column.
#[test]
fn volc_valid_and_malformed() {
    for m in [0, 1] {
        let c = ok(&format!("2\n{INIT2}VOLC\n{m}\n"));
        let p: &bloks3d::commands::volc::Volc = first(&c);
        assert_eq!(p.mode.value, m);
    }
    err_at(
        &format!("2\n{INIT2}VOLC\n2\n"),
        Dialect::Auto,
        17,
        1,
        "VOLC",
        "MODE",
    );
    err_at(
        &format!("2\n{INIT2}VOLC\non\n"),
        Dialect::Auto,
        17,
        1,
        "VOLC",
        "MODE",
    );
    let h = err_at("1\nVOLC\n1\n", Dialect::Auto, 2, 1, "VOLC", "order");
    assert!(h.contains("before INIT"), "{h}");
}

#[test]
fn runt_valid_and_malformed() {
    let c = ok(&format!("2\n{INIT2}RUNT\n0.5 0.01 0.1 0.25\n"));
    let p: &bloks3d::commands::runt::Runt = first(&c);
    assert_eq!(
        [
            p.time.value,
            p.tprint.value,
            p.tplot.value,
            p.trestart.value
        ],
        [0.5, 0.01, 0.1, 0.25]
    );
    // An interval longer than the run is legal but never written: a warning.
    let (src, c) = run(
        &format!("2\n{INIT2}RUNT\n0.5 0.01 0.1 1.0\n"),
        Dialect::Auto,
    );
    let w: Vec<String> = c.diags.iter().map(|d| d.headline(&src)).collect();
    assert!(
        w.iter()
            .any(|h| h.contains("warning") && h.contains("TRESTART") && h.contains("never")),
        "{w:?}"
    );
    for (rec, col, field) in [
        ("0 0.01 0.1 0.25", 1, "TIME"),
        ("0.5 -0.01 0.1 0.25", 5, "TPRINT"),
        ("0.5 0.01 nan 0.25", 10, "TPLOT"),
    ] {
        let text = format!("2\n{INIT2}RUNT\n{rec}\n");
        err_at(&text, Dialect::Auto, 17, col, "RUNT", field);
    }
    err_at(
        &format!("2\n{INIT2}RUNT\n0.5 0.01 0.1\n"),
        Dialect::Auto,
        17,
        12,
        "RUNT",
        "TRESTART",
    );
    let h = err_at("1\nRUNT\n1 1 1 1\n", Dialect::Auto, 2, 1, "RUNT", "order");
    assert!(h.contains("before INIT"), "{h}");
}

/// A GENM FILE slave must have been made for its master (its GENB FILE nind), or the run stops
/// on it: `check` says so first, at the slave's block number, naming both masters.
#[test]
fn genm_file_slave_made_for_another_master_is_an_error() {
    let a = CUBE.replacen("2 0 8 -1 6 0", "2 0 8 0 6 0", 1);
    let b = a.replacen("0.5 0.5 0.5", "0.8 0.5 0.5", 1);
    let head = format!(
        "3\n{INIT2}GENB\nFILE\n2\n{a}{b}GENM\nFILE\n2\n1 8 1 0\n0 0 1 2 3 4 5 6 7\n0\n1 8 1 0\n"
    );
    let line = head.lines().count() + 1;
    let text = format!("{head}1 0 1 2 3 4 5 6 7\n0\n");
    let m = err_at(&text, Dialect::Auto, line, 1, "GENM", "slave block");
    assert!(
        m.contains("block 1 has nind 0") && m.contains("master 1"),
        "{m}"
    );
    // Made for master 1, the second block is a valid slave of it.
    let b1 = b.replacen("2 0 8 0 6 0", "2 0 8 1 6 0", 1);
    ok(&text.replace(&b, &b1));
}
