//! Where the mesh files a URDF names are: `package://NAME/rest` URIs, `file://` URIs, absolute
//! and relative paths, resolved through a documented list of directories.

use std::path::{Path, PathBuf};

use crate::error::{KinematicsError, MissingMesh, Result};

/// The directories mesh references are resolved through, in search order.
///
/// For `package://NAME/rest`, each directory `D` below is tried as `D/NAME/rest` (a folder
/// holding packages) and, when `D` is itself named `NAME`, as `D/rest`:
///
/// 1. the explicit package paths, in the order given (the command line's `--package-path`);
/// 2. the entries of `ROS_PACKAGE_PATH` (colon-separated);
/// 3. the `share/` directory of each entry of `AMENT_PREFIX_PATH` (colon-separated);
/// 4. the URDF's own directory and each of its ancestors, nearest first: a
///    `package://example-robot-data/robots/…` URI of a URDF under
///    `…/share/example-robot-data/robots/` is found there.
///
/// A relative path is tried against the URDF's directory first, then against the same
/// directories in the same order. An absolute path and `file://` + an absolute path are taken
/// as they are. A file that is in none of them is a [`KinematicsError::MeshNotFound`] listing
/// every place looked at.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct PackagePaths {
    /// Explicit package directories, searched first.
    pub explicit: Vec<PathBuf>,
    /// The entries of `ROS_PACKAGE_PATH`.
    pub ros: Vec<PathBuf>,
    /// The `share/` directories of the entries of `AMENT_PREFIX_PATH`.
    pub ament_share: Vec<PathBuf>,
}

fn split(value: Option<std::ffi::OsString>) -> Vec<PathBuf> {
    value
        .map(|v| {
            std::env::split_paths(&v)
                .filter(|p| !p.as_os_str().is_empty())
                .collect()
        })
        .unwrap_or_default()
}

impl PackagePaths {
    /// The explicit directories `explicit`, then `ROS_PACKAGE_PATH` and `AMENT_PREFIX_PATH`
    /// read from the environment now.
    pub fn from_env(explicit: Vec<PathBuf>) -> Self {
        Self::new(
            explicit,
            std::env::var_os("ROS_PACKAGE_PATH"),
            std::env::var_os("AMENT_PREFIX_PATH"),
        )
    }

    /// The explicit directories, then the colon-separated values given for
    /// `ROS_PACKAGE_PATH` and `AMENT_PREFIX_PATH` (each prefix's `share/`).
    pub fn new(
        explicit: Vec<PathBuf>,
        ros_package_path: Option<std::ffi::OsString>,
        ament_prefix_path: Option<std::ffi::OsString>,
    ) -> Self {
        PackagePaths {
            explicit,
            ros: split(ros_package_path),
            ament_share: split(ament_prefix_path)
                .into_iter()
                .map(|p| p.join("share"))
                .collect(),
        }
    }

    /// The directories searched for a reference in the URDF `urdf`, in order (the URDF's
    /// directory and its ancestors last).
    fn search_dirs(&self, urdf_dir: &Path) -> Vec<PathBuf> {
        let mut dirs: Vec<PathBuf> = self
            .explicit
            .iter()
            .chain(&self.ros)
            .chain(&self.ament_share)
            .cloned()
            .collect();
        dirs.extend(urdf_dir.ancestors().map(Path::to_path_buf));
        dirs
    }

    /// The candidate files for `filename` (as the URDF writes it) in the URDF `urdf`, in
    /// search order.
    pub fn candidates(&self, filename: &str, urdf: &Path) -> Vec<PathBuf> {
        let urdf_dir = match urdf.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        if let Some(rest) = filename.strip_prefix("package://") {
            let (package, inside) = rest.split_once('/').unwrap_or((rest, ""));
            let mut out = Vec::new();
            for d in self.search_dirs(urdf_dir) {
                out.push(d.join(package).join(inside));
                if d.file_name().is_some_and(|n| n == package) {
                    out.push(d.join(inside));
                }
            }
            return out;
        }
        let path = Path::new(filename.strip_prefix("file://").unwrap_or(filename));
        if path.is_absolute() {
            return vec![path.to_path_buf()];
        }
        let mut out = vec![urdf_dir.join(path)];
        out.extend(self.search_dirs(urdf_dir).iter().map(|d| d.join(path)));
        out.dedup();
        out
    }

    /// The file `filename` of a `<mesh>` of link `link` in the URDF `urdf` refers to: the first
    /// candidate ([`PackagePaths::candidates`]) that is a file.
    pub fn resolve(&self, filename: &str, urdf: &Path, link: &str) -> Result<PathBuf> {
        let candidates = self.candidates(filename, urdf);
        candidates
            .iter()
            .find(|p| p.is_file())
            .cloned()
            .ok_or_else(|| {
                KinematicsError::MeshNotFound(Box::new(MissingMesh {
                    urdf: urdf.display().to_string(),
                    link: link.to_owned(),
                    mesh: filename.to_owned(),
                    looked: candidates.iter().map(|p| p.display().to_string()).collect(),
                }))
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tree(name: &str) -> PathBuf {
        let root = std::env::temp_dir().join(format!(
            "wrenchwalk-mesh-paths-{}-{name}",
            std::process::id()
        ));
        let _ = std::fs::remove_dir_all(&root);
        root
    }

    fn touch(p: &Path) {
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, b"solid x\nendsolid x\n").unwrap();
    }

    /// A fresh tree `name` holding a (placeholder) URDF at `urdf`: the tree and the file.
    fn tree_with_urdf(name: &str, urdf: &str) -> (PathBuf, PathBuf) {
        let root = tree(name);
        let file = root.join(urdf);
        touch(&file);
        (root, file)
    }

    #[test]
    fn a_package_uri_is_found_from_the_urdfs_ancestors_as_example_robot_data_lays_it_out() {
        let root = tree("erd");
        let share = root.join("prefix/share");
        let urdf = share.join("example-robot-data/robots/talos_data/robots/talos.urdf");
        let mesh = share.join("example-robot-data/robots/talos_data/meshes/v2/knee.stl");
        touch(&urdf);
        touch(&mesh);
        let paths = PackagePaths::new(Vec::new(), None, None);
        let uri = "package://example-robot-data/robots/talos_data/meshes/v2/knee.stl";
        assert_eq!(paths.resolve(uri, &urdf, "knee").unwrap(), mesh);
        // Relative, and relative from an ancestor.
        let up = paths
            .resolve("../meshes/v2/knee.stl", &urdf, "knee")
            .unwrap();
        assert_eq!(
            std::fs::canonicalize(up).unwrap(),
            std::fs::canonicalize(&mesh).unwrap()
        );
        assert_eq!(
            paths
                .resolve("talos_data/meshes/v2/knee.stl", &urdf, "knee")
                .unwrap(),
            mesh
        );
        let _ = std::fs::remove_dir_all(&root);
    }

    #[test]
    fn explicit_paths_come_before_the_environment_and_the_environment_before_the_ancestors() {
        let (root, urdf) = tree_with_urdf("order", "robot/urdf/r.urdf");
        let uri = "package://pkg/meshes/a.stl";
        // The same package in four places.
        let explicit = root.join("explicit");
        let ros = root.join("ros");
        let ament = root.join("ament");
        for d in [&explicit, &ros, &ament.join("share"), &root.join("robot")] {
            touch(&d.join("pkg/meshes/a.stl"));
        }
        let env = |p: &Path| Some(p.as_os_str().to_owned());
        let all = PackagePaths::new(vec![explicit.clone()], env(&ros), env(&ament));
        assert_eq!(
            all.resolve(uri, &urdf, "l").unwrap(),
            explicit.join("pkg/meshes/a.stl")
        );
        let no_explicit = PackagePaths::new(Vec::new(), env(&ros), env(&ament));
        assert_eq!(
            no_explicit.resolve(uri, &urdf, "l").unwrap(),
            ros.join("pkg/meshes/a.stl")
        );
        let ament_only = PackagePaths::new(Vec::new(), None, env(&ament));
        assert_eq!(
            ament_only.resolve(uri, &urdf, "l").unwrap(),
            ament.join("share/pkg/meshes/a.stl")
        );
        let none = PackagePaths::default();
        assert_eq!(
            none.resolve(uri, &urdf, "l").unwrap(),
            root.join("robot/pkg/meshes/a.stl")
        );
        // A package directory given itself (named as the package).
        let itself = PackagePaths::new(vec![explicit.join("pkg")], None, None);
        assert_eq!(
            itself.candidates(uri, &urdf)[..2],
            [
                explicit.join("pkg/pkg/meshes/a.stl"),
                explicit.join("pkg/meshes/a.stl")
            ]
        );
        let _ = std::fs::remove_dir_all(&root);
    }

    #[test]
    fn a_missing_mesh_names_the_file_the_link_and_every_place_looked_at() {
        let (root, urdf) = tree_with_urdf("missing", "a/b/r.urdf");
        let paths = PackagePaths::new(vec![root.join("extra")], None, None);
        let e = paths
            .resolve("package://nowhere/m.stl", &urdf, "foot")
            .unwrap_err();
        let text = e.to_string();
        assert!(text.contains("package://nowhere/m.stl"), "{text}");
        assert!(text.contains("`foot`"), "{text}");
        assert!(text.contains(&root.join("extra/nowhere/m.stl").display().to_string()));
        assert!(text.contains(&root.join("a/b/nowhere/m.stl").display().to_string()));
        assert!(text.contains("--package-path"), "{text}");
        let KinematicsError::MeshNotFound(missing) = e else {
            panic!("{e:?}")
        };
        // The explicit one, then the URDF's directory and each ancestor.
        assert_eq!(
            missing.looked.len(),
            1 + urdf.parent().unwrap().ancestors().count()
        );
        let _ = std::fs::remove_dir_all(&root);
    }
}
