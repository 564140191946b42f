//! Fuzzing the URDF reader: valid URDF texts mutated at random (byte edits, truncations,
//! attribute values swapped for NaN, inf, huge, negative, empty or malformed ones, deleted and
//! duplicated elements, random tips). `parse_chain` and `RobotModel::from_urdf` (what the
//! packer builds) must never panic, and either accept with a
//! chain that passes `Chain::validate` (and whose dynamics at rest are finite) or refuse with a
//! non-empty message.
//!
//! The texts are written here (a two-link arm with a flange and a finger as in `tests/urdf.rs`,
//! generated chains of 1 to 13 joints with assorted axes and a branch) plus the committed Table I
//! fixture `tests/data/table_one.urdf`; nothing depends on the Python environment. 512 cases,
//! proptest seeded (`RngSeed::Fixed`, see [`config`]), no regression files written. With
//! `QDDOT_FUZZ_STATS=1` each case's outcome is printed (accepted, or the refusal's kind).

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests may unwrap (house rule)

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

const TABLE_ONE: &str = include_str!("data/table_one.urdf");

const BOX_INERTIA: &str = r#"<inertial><origin xyz="0.1 0 0" rpy="0.1 0.2 0.3"/><mass value="2"/><inertia ixx="0.01" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial>"#;

/// The two-link arm of `tests/urdf.rs`: a revolute and a continuous joint, a fixed flange and a
/// prismatic finger.
fn two_link() -> String {
    format!(
        r#"<?xml version="1.0"?>
<robot name="two">
  <link name="base"/>
  <link name="l1">{BOX_INERTIA}</link>
  <link name="l2">{BOX_INERTIA}</link>
  <link name="flange"><inertial><mass value="0.5"/><inertia ixx="1e-3" iyy="1e-3" izz="1e-3"/></inertial></link>
  <link name="finger"><inertial><mass value="0.1"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5"/></inertial></link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/><origin xyz="0 0 0.3"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="2"/>
  </joint>
  <joint name="j2" type="continuous">
    <parent link="l1"/><child link="l2"/><origin xyz="0 0 0.5" rpy="0 0 0"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="fix" type="fixed"><parent link="l2"/><child link="flange"/><origin xyz="0.4 0 0"/></joint>
  <joint name="slide" type="prismatic"><parent link="flange"/><child link="finger"/><origin xyz="0.05 0 0"/><axis xyz="1 0 0"/><limit lower="0" upper="0.04" effort="10" velocity="0.1"/></joint>
</robot>"#
    )
}

/// A chain of `n` revolute joints (axes cycling through z, x, −y, an oblique one, −z), a fixed
/// joint folded into joint 2, and a two-link branch on link 1 (so that a tip in the branch is a
/// different chain).
fn generated(n: usize) -> String {
    let axes = ["0 0 1", "1 0 0", "0 -1 0", "0.3 -0.5 0.8", "0 0 -1"];
    let mut s =
        String::from("<?xml version=\"1.0\"?>\n<robot name=\"gen\">\n  <link name=\"base\"/>\n");
    for i in 1..=n {
        let m = 0.5 + 0.1 * i as f64;
        s += &format!(
            r#"  <link name="l{i}"><inertial><origin xyz="0.02 {} 0.05" rpy="0 0.3 {}"/><mass value="{m}"/><inertia ixx="0.003" ixy="0.0001" ixz="0" iyy="0.004" iyz="0" izz="0.005"/></inertial></link>
"#,
            -0.01 * i as f64,
            0.2 * i as f64
        );
        let parent = match i {
            1 => "base".to_string(),
            2 => "mid".to_string(),
            _ => format!("l{}", i - 1),
        };
        s += &format!(
            r#"  <joint name="j{i}" type="revolute"><parent link="{parent}"/><child link="l{i}"/><origin xyz="0.05 0 0.2" rpy="{} 0 0.1"/><axis xyz="{}"/><limit lower="-1.5" upper="1.5" effort="20" velocity="1"/></joint>
"#,
            0.5 * i as f64,
            axes[i % axes.len()]
        );
    }
    s += r#"  <link name="mid"/>
  <joint name="fmid" type="fixed"><parent link="l1"/><child link="mid"/><origin xyz="0 0.1 0" rpy="0.2 0 0"/></joint>
  <link name="b1"><inertial><mass value="0.3"/><inertia ixx="1e-4" iyy="1e-4" izz="1e-4"/></inertial></link>
  <link name="b2"><inertial><mass value="0.2"/><inertia ixx="1e-4" iyy="1e-4" izz="1e-4"/></inertial></link>
  <joint name="jb1" type="continuous"><parent link="l1"/><child link="b1"/><origin xyz="0 -0.1 0"/><axis xyz="0 1 0"/></joint>
  <joint name="jb2" type="revolute"><parent link="b1"/><child link="b2"/><origin xyz="0 -0.1 0"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="5" velocity="1"/></joint>
</robot>
"#;
    s
}

/// Replacement attribute values.
const VALUES: [&str; 22] = [
    "NaN", "nan", "inf", "-inf", "1e308", "1e400", "-1e308", "-1", "-0.5", "0", "-0", "", " ",
    "1 2", "1 2 3 4", "0 0 0", "abc", "1e-320", "0x10", "1,5", "+.5e-3", "&amp;",
];

/// Bytes a byte edit may write.
const BYTES: &[u8] = b"<>\"'/= \n-.e0123456789abcxyz&;!?\xc3\xa9";

/// The spans `(start, end)` of every attribute value (between `="` and `"`).
fn value_spans(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i + 1 < b.len() {
        if b[i] == b'=' && b[i + 1] == b'"' {
            let start = i + 2;
            if let Some(len) = b[start..].iter().position(|&c| c == b'"') {
                out.push((start, start + len));
                i = start + len;
            }
        }
        i += 1;
    }
    out
}

/// The spans of every element named `tag` (`<tag .../>` or `<tag ...>...</tag>`, no nesting of
/// the same tag).
fn element_spans(text: &str, tag: &str) -> Vec<(usize, usize)> {
    let open = format!("<{tag}");
    let close = format!("</{tag}>");
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(s) = text[from..].find(&open).map(|s| s + from) {
        let after = s + open.len();
        let Some(gt) = text[after..].find('>').map(|g| g + after) else {
            break;
        };
        let end = if text[..gt].ends_with('/') {
            gt + 1
        } else if let Some(c) = text[gt..].find(&close) {
            gt + c + close.len()
        } else {
            gt + 1
        };
        out.push((s, end));
        from = s + 1;
    }
    out
}

/// One mutation: `(kind, a, b, c)` with `a`, `b`, `c` picking positions and values.
fn mutate(text: &mut String, (kind, a, b, c): (u8, usize, usize, usize)) {
    let len = text.len();
    match kind % 7 {
        // A byte replaced, inserted or deleted (made valid UTF-8 again lossily).
        0 => {
            let mut bytes = text.clone().into_bytes();
            let at = if len == 0 { 0 } else { a % len };
            let byte = BYTES[b % BYTES.len()];
            match c % 3 {
                0 if at < bytes.len() => bytes[at] = byte,
                1 => bytes.insert(at.min(bytes.len()), byte),
                _ if at < bytes.len() => {
                    bytes.remove(at);
                }
                _ => {}
            }
            *text = String::from_utf8_lossy(&bytes).into_owned();
        }
        // Truncation (at a char boundary).
        1 => {
            let mut at = if len == 0 { 0 } else { a % len };
            while !text.is_char_boundary(at) {
                at -= 1;
            }
            text.truncate(at);
        }
        // An attribute value swapped.
        2 | 3 => {
            let spans = value_spans(text);
            if !spans.is_empty() {
                let (s, e) = spans[a % spans.len()];
                text.replace_range(s..e, VALUES[b % VALUES.len()]);
            }
        }
        // An element deleted.
        4 => {
            let tags = [
                "joint", "link", "inertial", "axis", "origin", "mass", "inertia", "limit",
                "parent", "child",
            ];
            let spans = element_spans(text, tags[b % tags.len()]);
            if !spans.is_empty() {
                let (s, e) = spans[a % spans.len()];
                text.replace_range(s..e, "");
            }
        }
        // A joint (or link) duplicated, as it is or with its child renamed to another link.
        5 => {
            let tag = if c % 2 == 0 { "joint" } else { "link" };
            let spans = element_spans(text, tag);
            if !spans.is_empty() {
                let (s, e) = spans[a % spans.len()];
                let mut copy = text[s..e].to_string();
                if b % 2 == 1 {
                    copy = copy.replacen("name=\"", "name=\"dup_", 1);
                }
                text.insert_str(e, &copy);
            }
        }
        // Two attribute values exchanged.
        _ => {
            let spans = value_spans(text);
            if spans.len() >= 2 {
                let (i, j) = (a % spans.len(), b % spans.len());
                let (i, j) = (i.min(j), i.max(j));
                if i != j {
                    let (vi, vj) = (
                        text[spans[i].0..spans[i].1].to_string(),
                        text[spans[j].0..spans[j].1].to_string(),
                    );
                    // The later one first, so the earlier span stays valid.
                    text.replace_range(spans[j].0..spans[j].1, &vi);
                    text.replace_range(spans[i].0..spans[i].1, &vj);
                }
            }
        }
    }
}

/// Link names in a text (for tips), and a few that are not.
fn tip_of(text: &str, pick: usize) -> Option<String> {
    let mut names: Vec<String> = element_spans(text, "link")
        .into_iter()
        .filter_map(|(s, e)| {
            let el = &text[s..e];
            let n = el.find("name=\"")? + 6;
            let len = el[n..].find('"')?;
            Some(el[n..n + len].to_string())
        })
        .collect();
    names.push("no_such_link".into());
    names.push(String::new());
    match pick % (names.len() + 2) {
        k if k < names.len() => Some(names[k].clone()),
        _ => None,
    }
}

/// Masses and inertias below 1e6, lengths below 1e3 m: a chain whose dynamics must be finite.
fn plausible(chain: &kinematics::Chain) -> bool {
    let lengths = chain.joints.iter().all(|j| j.origin().norm() < 1e3)
        && chain.links.iter().all(|l| l.com.norm() < 1e3);
    let masses = chain
        .links
        .iter()
        .all(|l| l.mass < 1e6 && l.inertia_com.amax() < 1e6);
    lengths && masses
}

/// Parses; checks the outcome (see the module docs).
fn check(text: &str, tip: Option<&str>) -> Result<(), TestCaseError> {
    // What `harness pack --robot` builds from the URDF (the chain, the derived defaults, the
    // default layout, the validation): never panics, accepts only a description that
    // validates, or refuses with a message.
    match robot::RobotModel::from_urdf(text, "fuzz.urdf", tip, None, None) {
        Ok(m) => {
            if let Err(e) = m.validate() {
                return Err(TestCaseError::fail(format!(
                    "from_urdf accepted a description that does not validate: {e}\n{text}"
                )));
            }
            prop_assert!(robot::RobotModel::from_json(&m.to_json()).is_ok());
        }
        Err(e) => prop_assert!(!e.to_string().trim().is_empty()),
    }
    let result = robot::parse_chain(text, tip);
    if std::env::var_os("QDDOT_FUZZ_STATS").is_some() {
        match &result {
            Ok(c) => eprintln!("FUZZ ok {}", c.joints.len()),
            Err(e) => eprintln!("FUZZ err {:?}", e.problem),
        }
    }
    match result {
        Ok(c) => {
            let n = c.joints.len();
            prop_assert!((1..=robot::urdf::MAX_JOINTS).contains(&n));
            prop_assert_eq!(c.links.len(), n);
            prop_assert_eq!(c.lumped.len(), n);
            let chain = robot::model::chain_of(&c, &vec![0.1; n]);
            if let Err(e) = chain.validate() {
                return Err(TestCaseError::fail(format!(
                    "accepted a chain that does not validate: {e}\n{text}"
                )));
            }
            if !plausible(&chain) {
                // Accepted, valid, but with a length so large that the dynamics may overflow
                // (masses and inertias beyond 1e6 are refused since the fuzz found
                // `<mass value="1e308">` giving τ = NaN; lengths have no bound): the dynamics
                // are checked only below it.
                return Ok(());
            }
            let mut ws = kinematics::Workspace::for_chain(&chain);
            let q = vec![0.3; n];
            let tau = kinematics::rnea(&chain, &mut ws, &q, &vec![0.2; n], &vec![0.0; n]).to_vec();
            prop_assert!(
                tau.iter().all(|t| t.is_finite()),
                "τ {:?} at rest from an accepted URDF:\n{}",
                tau,
                text
            );
            let qdd = kinematics::aba(&chain, &mut ws, &q, &vec![0.2; n], &tau, false);
            prop_assert!(
                qdd.iter().all(|a| a.is_finite()),
                "q̈ {:?} from an accepted URDF:\n{}",
                qdd,
                text
            );
        }
        Err(e) => {
            prop_assert!(!e.message.trim().is_empty(), "empty message: {:?}", e);
            prop_assert!(!e.to_string().trim().is_empty());
        }
    }
    Ok(())
}

/// 512 cases from a fixed seed; `QDDOT_FUZZ_CASES` and `QDDOT_FUZZ_SEED` change them for a
/// longer exploration (`QDDOT_FUZZ_CASES=100000 cargo test --release -p robot --test fuzz`).
fn config() -> Config {
    let env = |k: &str| std::env::var(k).ok().and_then(|v| v.parse::<u64>().ok());
    Config {
        cases: env("QDDOT_FUZZ_CASES").map_or(512, |c| c as u32),
        rng_seed: RngSeed::Fixed(env("QDDOT_FUZZ_SEED").unwrap_or(0x0dd0_7ab1e)),
        failure_persistence: None,
        ..Config::default()
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn mutated_urdfs_never_panic(
        base in 0usize..4,
        n in 1usize..=13,
        edits in prop::collection::vec((any::<u8>(), any::<usize>(), any::<usize>(), any::<usize>()), 0..5),
        tip in any::<usize>(),
    ) {
        let mut text = match base {
            0 => two_link(),
            1 => TABLE_ONE.to_string(),
            _ => generated(n),
        };
        for e in &edits {
            mutate(&mut text, *e);
        }
        let tip = tip_of(&text, tip);
        check(&text, tip.as_deref())?;
    }
}

#[test]
fn the_unmutated_texts_are_accepted() {
    // The fuzz starts from valid robots (otherwise it would test refusals only).
    assert_eq!(
        robot::parse_chain(&two_link(), None).unwrap().joints.len(),
        2
    );
    assert_eq!(robot::parse_chain(TABLE_ONE, None).unwrap().joints.len(), 7);
    for n in 1..=12 {
        let c = robot::parse_chain(&generated(n), Some(&format!("l{n}"))).unwrap();
        assert_eq!(c.joints.len(), n);
        robot::model::chain_of(&c, &vec![0.1; n])
            .validate()
            .unwrap();
    }
    // 13 joints are refused; the branch is a chain of its own.
    assert!(robot::parse_chain(&generated(13), Some("l13")).is_err());
    let branch = robot::parse_chain(&generated(3), Some("b2")).unwrap();
    assert_eq!(branch.joints.len(), 3);
}
