//! `--package-path DIRS`: where the URDF's `package://NAME/...` meshes are
//! looked for, shared by every command that loads a scenario (`check`,
//! `grasp`, `trial`, `trials`).
//!
//! Each value is a list separated like `ROS_PACKAGE_PATH` (`:` on Unix),
//! and the flag repeats; its directories come first, in the order given,
//! then those of `ROS_PACKAGE_PATH` when it is set. The rule that finds a
//! package in them is `palpate_kinematics::PackagePath`'s. The search path
//! changes where files are read from, never the scenario: it is in no
//! record and not in the fingerprint.

use std::ffi::OsStr;
use std::path::PathBuf;

use palpate::scenario::PackagePath;
use palpate_kinematics::ROS_PACKAGE_PATH;

/// The flag, flattened into each command's arguments.
#[derive(Debug, Clone, Default, PartialEq, Eq, clap::Args)]
pub struct PackagePathArgs {
    /// Directories holding ROS packages, for the URDF's `package://NAME/...`
    /// meshes: colon-separated, repeatable; searched before those of
    /// ROS_PACKAGE_PATH.
    #[arg(long = "package-path", value_name = "DIRS")]
    pub package_path: Vec<PathBuf>,
}

impl PackagePathArgs {
    /// The search path: the flag's directories, then `ROS_PACKAGE_PATH`'s.
    #[must_use]
    pub fn search_path(&self) -> PackagePath {
        self.search_path_with_env(std::env::var_os(ROS_PACKAGE_PATH).as_deref())
    }

    /// [`Self::search_path`] with the environment variable's value given
    /// (`None`: not set).
    #[must_use]
    pub fn search_path_with_env(&self, env: Option<&OsStr>) -> PackagePath {
        self.package_path
            .iter()
            .fold(PackagePath::default(), |path, list| {
                path.followed_by(PackagePath::from_list(list.as_os_str()))
            })
            .followed_by(PackagePath::from_env_value(env))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_flags_directories_come_first_in_order_then_the_environments() {
        let args = PackagePathArgs {
            package_path: vec!["/a:/b".into(), "/c".into()],
        };
        let path = args.search_path_with_env(Some(OsStr::new("/ros/share:/ws")));
        assert_eq!(
            path.dirs(),
            ["/a", "/b", "/c", "/ros/share", "/ws"]
                .map(PathBuf::from)
                .as_slice()
        );
        assert_eq!(args.search_path_with_env(None).dirs().len(), 3);
        assert!(
            PackagePathArgs::default()
                .search_path_with_env(None)
                .is_empty()
        );
    }

    #[test]
    fn the_flag_parses_repeated_and_colon_separated() {
        use clap::Parser;
        #[derive(Debug, Parser)]
        struct Cli {
            #[command(flatten)]
            packages: PackagePathArgs,
        }
        let cli =
            Cli::try_parse_from(["x", "--package-path", "/a:/b", "--package-path=/c"]).unwrap();
        assert_eq!(
            cli.packages.search_path_with_env(None).dirs(),
            ["/a", "/b", "/c"].map(PathBuf::from).as_slice()
        );
    }
}
