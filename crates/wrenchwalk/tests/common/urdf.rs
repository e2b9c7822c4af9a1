//! Edits of the fixture robot's URDF text shared by the tests (the integration tests reach it as
//! `crate::urdf`; `init::feet`'s unit tests include this file by path).

/// The fixture's URDF without its sole links `l_sole`, `r_sole` (links and fixed joints).
pub(crate) fn without_sole_links(urdf: &str) -> String {
    let mut out = urdf.to_owned();
    for side in ["l", "r"] {
        for (open, close) in [
            (format!("<link name=\"{side}_sole\">"), "</link>"),
            (format!("<joint name=\"{side}_sole_joint\""), "</joint>"),
        ] {
            let start = out.find(&open).unwrap();
            let end = start + out[start..].find(close).unwrap() + close.len();
            out.replace_range(start..end, "");
        }
    }
    assert!(!out.contains("link=\"l_sole\"") && !out.contains("link=\"r_sole\""));
    out
}

/// The fixture's URDF without its sole links, its feet `l_foot`, `r_foot` renamed
/// `l_foot_roll`, `r_foot_roll`: no link is named like a sole.
pub(crate) fn soleless(urdf: &str) -> String {
    let mut out = without_sole_links(urdf);
    for side in ["l", "r"] {
        out = out.replace(
            &format!("\"{side}_foot\""),
            &format!("\"{side}_foot_roll\""),
        );
    }
    out
}
