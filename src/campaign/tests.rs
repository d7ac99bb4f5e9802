//! The campaign file: sets, grid, members, and an error naming file, line and key for each
//! kind of bad file.

use super::*;
use std::fs;

const TEMPLATE: &str = "1\nINIT\n${stress} 0\n// friction\n${mu}\n";

fn setup(campaign: &str) -> (tempfile::TempDir, PathBuf) {
    let d = tempfile::tempdir().unwrap();
    fs::write(d.path().join("t.deck.in"), TEMPLATE).unwrap();
    let f = d.path().join("c.toml");
    fs::write(&f, campaign).unwrap();
    (d, f)
}

fn error(campaign: &str) -> String {
    let (_d, f) = setup(campaign);
    let e = Campaign::read(&f, None).unwrap_err();
    format!("{e:#}")
}

#[test]
fn grid_and_sets_make_members_with_seeds() {
    let (_d, f) = setup(
        r#"deck = "t.deck.in"
replicates = 2
seed = 7
threads = 2
[[sets]]
mu = 0.5
[[sets]]
mu = "0.6"
[grid]
stress = [158e3, 248000]
[responses]
peak = "peak_shear_stress"
"#,
    );
    let c = Campaign::read(&f, None).unwrap();
    let p = &c.plan;
    assert_eq!(p.params, ["mu", "stress"]);
    assert_eq!(p.swept, ["mu", "stress"]);
    assert_eq!(p.deck_name, "t.deck");
    assert_eq!(p.threads, 2);
    assert_eq!(p.members.len(), 8);
    let m = &p.members[3];
    assert_eq!(
        (m.id.as_str(), m.set, m.replicate, m.seed),
        ("s1-r1", 1, 1, 8)
    );
    assert_eq!(m.values, ["0.5", "248000"]);
    assert_eq!(c.decks[3], "1\nINIT\n248000 0\n// friction\n0.5\n");
    assert_eq!(p.members[7].values, ["0.6", "248000"]);
    assert_eq!(c.out, f.with_extension(""));
    // The plan round-trips through its file.
    let out = c.prepare().unwrap();
    assert_eq!(&Plan::read(&out).unwrap(), p);
    assert_eq!(
        fs::read_to_string(out.join("s3-r0/t.deck")).unwrap(),
        c.decks[6]
    );
}

#[test]
fn a_changed_template_empties_the_member_folder() {
    let (d, f) = setup(
        "deck = \"t.deck.in\"\n[grid]\nstress = [1]\nmu = [2]\n[responses]\nb = \"blocks\"\n",
    );
    let c = Campaign::read(&f, None).unwrap();
    let out = c.prepare().unwrap();
    fs::write(out.join("s0-r0/member.toml"), "status = \"done\"").unwrap();
    c.prepare().unwrap();
    assert!(out.join("s0-r0/member.toml").is_file(), "same deck: kept");
    fs::write(
        d.path().join("t.deck.in"),
        format!("{TEMPLATE}// changed\n"),
    )
    .unwrap();
    Campaign::read(&f, None).unwrap().prepare().unwrap();
    assert!(
        !out.join("s0-r0/member.toml").exists(),
        "changed deck: emptied"
    );
}

#[test]
fn unknown_placeholder_names_the_template_line() {
    let (d, f) = setup("deck = \"t.deck.in\"\n[grid]\nstress = [1]\n[responses]\nb = \"blocks\"\n");
    let e = format!("{:#}", Campaign::read(&f, None).unwrap_err());
    let t = d.path().join("t.deck.in");
    assert!(
        e.contains(&format!("{}:5: unknown placeholder ${{mu}}", t.display()))
            && e.contains("stress"),
        "{e}"
    );
}

#[test]
fn unused_parameter_names_the_campaign_line() {
    let e = error(
        "deck = \"t.deck.in\"\n[grid]\nstress = [1]\nmu = [2]\nphi = [3]\n[responses]\nb = \"blocks\"\n",
    );
    assert!(e.contains("c.toml:5: parameter `phi` is not used"), "{e}");
}

#[test]
fn missing_deck_names_the_key() {
    let e = error("deck = \"nope.deck\"\n[responses]\nb = \"blocks\"\n");
    assert!(
        e.contains("c.toml:1: deck: cannot read the deck template") && e.contains("nope.deck"),
        "{e}"
    );
    let e = error("[responses]\nb = \"blocks\"\n");
    assert!(
        e.contains("c.toml") && e.contains("missing field `deck`"),
        "{e}"
    );
}

#[test]
fn bad_grid_names_line_and_key() {
    let e =
        error("deck = \"t.deck.in\"\n[grid]\nmu = [2]\nstress = 5\n[responses]\nb = \"blocks\"\n");
    assert!(
        e.contains("c.toml:4: grid.stress: expected a non-empty array")
            && e.contains("found integer"),
        "{e}"
    );
    let e =
        error("deck = \"t.deck.in\"\n[grid]\nmu = [2]\nstress = []\n[responses]\nb = \"blocks\"\n");
    assert!(
        e.contains("c.toml:4: grid.stress:") && e.contains("an empty array"),
        "{e}"
    );
    let e = error(
        "deck = \"t.deck.in\"\n[grid]\nmu = [2]\nstress = [1, true]\n[responses]\nb = \"blocks\"\n",
    );
    assert!(
        e.contains("c.toml:4: grid.stress:") && e.contains("boolean"),
        "{e}"
    );
}

#[test]
fn unknown_response_names_line_and_key() {
    let e = error(
        "deck = \"t.deck.in\"\n[grid]\nmu = [2]\nstress = [1]\n[responses]\nb = \"blocks\"\npeak = \"peak_stress\"\n",
    );
    assert!(
        e.contains("c.toml:7: responses.peak: unknown response `peak_stress`"),
        "{e}"
    );
    let e = error("deck = \"t.deck.in\"\n[grid]\nmu = [2]\nstress = [1]\n[responses]\n");
    assert!(
        e.contains("c.toml:5: responses: expected at least one response"),
        "{e}"
    );
}

#[test]
fn unknown_key_and_bad_numbers_name_the_line() {
    let e = error("deck = \"t.deck.in\"\nreplicate = 3\n[responses]\nb = \"blocks\"\n");
    assert!(
        e.contains("c.toml:2:") && e.contains("unknown field `replicate`"),
        "{e}"
    );
    let e = error(
        "deck = \"t.deck.in\"\nreplicates = 0\n[grid]\nmu = [2]\nstress = [1]\n[responses]\nb = \"blocks\"\n",
    );
    assert!(
        e.contains("c.toml:2: replicates: expected an integer ≥ 1, found 0"),
        "{e}"
    );
    let e = error(
        "deck = \"t.deck.in\"\n[[sets]]\nmu = 1\nstress = 2\n[[sets]]\nmu = 3\n[responses]\nb = \"blocks\"\n",
    );
    assert!(
        e.contains("c.toml:5: sets: expected the keys of the first set (mu, stress)"),
        "{e}"
    );
}

#[test]
fn a_library_directive_may_hold_a_placeholder() {
    let d = tempfile::tempdir().unwrap();
    fs::create_dir_all(d.path().join("libs")).unwrap();
    fs::write(d.path().join("libs/a.lib"), "x").unwrap();
    fs::write(
        d.path().join("t.deck.in"),
        "// bloks3d-library: libs/${shape}.lib\n1\n",
    )
    .unwrap();
    let f = d.path().join("c.toml");
    fs::write(
        &f,
        "deck = \"t.deck.in\"\n[grid]\nshape = [\"a\"]\n[responses]\nb = \"blocks\"\n",
    )
    .unwrap();
    let c = Campaign::read(&f, None).unwrap();
    let lib = fs::canonicalize(d.path().join("libs/a.lib")).unwrap();
    assert_eq!(
        c.plan.members[0].library.as_deref(),
        Some(lib.to_str().unwrap())
    );
    fs::write(
        &f,
        "deck = \"t.deck.in\"\n[grid]\nshape = [\"a\", \"b\"]\n[responses]\nb = \"blocks\"\n",
    )
    .unwrap();
    let e = format!("{:#}", Campaign::read(&f, None).unwrap_err());
    assert!(
        e.contains("bloks3d-library: no such file")
            && e.contains("b.lib")
            && e.contains("parameter set 1"),
        "{e}"
    );
}

#[test]
fn responses_may_hold_placeholders() {
    let (_d, f) = setup(
        "deck = \"t.deck.in\"\n[grid]\nstress = [1]\nmu = [5, 10]\n[responses]\ns = \"shear_stress_at(mm=${mu})\"\n",
    );
    let c = Campaign::read(&f, None).unwrap();
    let r = c.plan.member_responses(&c.plan.members[1]).unwrap();
    assert_eq!(r[0].1, Response::ShearStressAt { mm: 10.0 });
    let e = error(
        "deck = \"t.deck.in\"\n[grid]\nstress = [1]\nmu = [5]\n[responses]\ns = \"shear_stress_at(mm=${phi})\"\n",
    );
    assert!(
        e.contains("c.toml:6: responses.s: unknown placeholder ${phi}"),
        "{e}"
    );
    let e = error(
        "deck = \"t.deck.in\"\n[grid]\nstress = [1]\nmu = [5, \"x\"]\n[responses]\ns = \"shear_stress_at(mm=${mu})\"\n",
    );
    assert!(
        e.contains("c.toml:6: responses.s: shear_stress_at: mm: expected a number, found `x`"),
        "{e}"
    );
}
