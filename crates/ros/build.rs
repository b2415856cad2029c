//! Generates the ROS message types from the definitions vendored in `msg/`.
//!
//! A build script rather than `roslibrust::generate_ros_types!`: the macro
//! resolves a relative path against the compiler's working directory and
//! cannot tell cargo to rerun when a `.msg` file changes; here the path is
//! the manifest's and every definition is a `rerun-if-changed`.

use std::path::PathBuf;

fn main() {
    let manifest = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").expect("set by cargo"));
    let msg = manifest.join("msg");
    println!("cargo:rerun-if-changed={}", msg.display());
    let (tokens, dependent_paths) =
        roslibrust_codegen::find_and_generate_ros_messages_without_ros_package_path(vec![msg])
            .unwrap_or_else(|err| panic!("generating ROS types from crates/ros/msg: {err}"));
    for path in dependent_paths {
        println!("cargo:rerun-if-changed={}", path.display());
    }
    let out =
        PathBuf::from(std::env::var_os("OUT_DIR").expect("set by cargo")).join("ros_types.rs");
    std::fs::write(&out, tokens.to_string())
        .unwrap_or_else(|err| panic!("writing {}: {err}", out.display()));
}
