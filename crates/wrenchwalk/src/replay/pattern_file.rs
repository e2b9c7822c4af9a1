//! Reading a `pattern.csv` (as `wrenchwalk walk` writes it) into what the simulator plays.

use nalgebra::{DVector, Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use wrenchwalk_sim::Reference;

use crate::error::CliError;

/// The last pose column before the joint columns.
const LAST_FIXED_COLUMN: &str = "right_sole_qz";

fn parse_error(file: &str, line: usize, field: &str, message: impl Into<String>) -> CliError {
    CliError::Parse {
        file: file.to_string(),
        field: format!("line {line}, column `{field}`"),
        message: message.into(),
    }
}

/// Reads a pattern CSV: sample times, the feet in support (`*_foothold` ≥ 0), the planned CoM,
/// the pelvis pose and every joint column after the sole poses. `sole_links` names the left
/// and right sole links the pattern's feet are.
pub fn read_reference(
    text: &str,
    file: &str,
    sole_links: [String; 2],
) -> Result<Reference, CliError> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let Some((_, header)) = lines.next() else {
        return Err(parse_error(file, 1, "t", "the file is empty"));
    };
    let columns: Vec<&str> = header.split(',').map(str::trim).collect();
    let find = |name: &str| {
        columns
            .iter()
            .position(|c| *c == name)
            .ok_or_else(|| CliError::Parse {
                file: file.to_string(),
                field: "header".into(),
                message: format!(
                    "no column `{name}` (is this a pattern.csv from `wrenchwalk walk`?)"
                ),
            })
    };
    let t = find("t")?;
    let feet = [find("left_foothold")?, find("right_foothold")?];
    let com = [find("com_x")?, find("com_y")?, find("com_z")?];
    let pelvis: Vec<usize> = ["x", "y", "z", "qw", "qx", "qy", "qz"]
        .iter()
        .map(|c| find(&format!("pelvis_{c}")))
        .collect::<Result<_, _>>()?;
    let first_joint = find(LAST_FIXED_COLUMN)? + 1;
    let joint_names: Vec<String> = columns[first_joint..]
        .iter()
        .map(|s| s.to_string())
        .collect();
    if joint_names.is_empty() {
        return Err(CliError::Parse {
            file: file.to_string(),
            field: "header".into(),
            message: "no joint columns after the sole poses".into(),
        });
    }
    let mut r = Reference {
        times: Vec::new(),
        joint_names,
        q: Vec::new(),
        pelvis: Vec::new(),
        com: Vec::new(),
        support: Vec::new(),
        sole_links,
    };
    for (i, line) in lines {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() != columns.len() {
            return Err(parse_error(
                file,
                i + 1,
                columns[0],
                format!("{} values for {} columns", cells.len(), columns.len()),
            ));
        }
        let num = |k: usize| {
            cells[k]
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    parse_error(
                        file,
                        i + 1,
                        columns[k],
                        format!("`{}` is not a finite number", cells[k]),
                    )
                })
        };
        r.times.push(num(t)?);
        r.support.push([num(feet[0])? >= 0.0, num(feet[1])? >= 0.0]);
        r.com
            .push(Vector3::new(num(com[0])?, num(com[1])?, num(com[2])?));
        let p: Vec<f64> = pelvis.iter().map(|&k| num(k)).collect::<Result<_, _>>()?;
        let q = Quaternion::new(p[3], p[4], p[5], p[6]);
        if !(q.norm() > 0.5) {
            return Err(parse_error(
                file,
                i + 1,
                "pelvis_qw",
                "the pelvis quaternion is not a rotation",
            ));
        }
        r.pelvis.push(Isometry3::from_parts(
            Translation3::new(p[0], p[1], p[2]),
            UnitQuaternion::new_normalize(q),
        ));
        let joints: Vec<f64> = (first_joint..columns.len())
            .map(num)
            .collect::<Result<_, _>>()?;
        r.q.push(DVector::from_vec(joints));
    }
    Ok(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEADER: &str = "t,phase,step,left_foothold,right_foothold,com_x,com_y,com_z,pelvis_x,pelvis_y,pelvis_z,pelvis_qw,pelvis_qx,pelvis_qy,pelvis_qz,right_sole_qz,j1,j2";

    fn soles() -> [String; 2] {
        ["l_sole".into(), "r_sole".into()]
    }

    #[test]
    fn reads_rows() {
        let text = format!(
            "{HEADER}\n0,start,0,0,1,0.1,0.2,0.8,0,0,0.9,1,0,0,0,0,0.5,-0.5\n0.005,swing,1,-1,1,0.1,0.2,0.8,0,0,0.9,1,0,0,0,0,0.6,-0.4\n"
        );
        let r = read_reference(&text, "p.csv", soles()).unwrap();
        assert_eq!(r.joint_names, ["j1", "j2"]);
        assert_eq!(r.support, [[true, true], [false, true]]);
        assert_eq!(r.q[1][0], 0.6);
        assert_eq!(r.pelvis[0].translation.vector.z, 0.9);
        r.validate().unwrap();
    }

    #[test]
    fn errors_name_line_and_column() {
        let text = format!("{HEADER}\n0,start,0,0,1,0.1,x,0.8,0,0,0.9,1,0,0,0,0,0.5,-0.5\n");
        let e = read_reference(&text, "p.csv", soles())
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 2") && e.contains("com_y"), "{e}");
        let e = read_reference("a,b\n1,2\n", "p.csv", soles())
            .unwrap_err()
            .to_string();
        assert!(e.contains("`t`"), "{e}");
        let e = read_reference("", "p.csv", soles())
            .unwrap_err()
            .to_string();
        assert!(e.contains("empty"), "{e}");
    }
}
