//! Build script: links the system IPOPT library when the cargo feature `ipopt` is on.
//!
//! Without the feature it does nothing, so the default build needs no system library.
//! With it, IPOPT is located through pkg-config (package name `ipopt`; on Debian it comes
//! with `coinor-libipopt-dev`). Only the shared library is linked (`dylib=ipopt`): it
//! carries its own dependencies (MUMPS, BLAS, LAPACK, gfortran), whereas Debian's static
//! archive would need all of them listed by hand.

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-env-changed=CARGO_FEATURE_IPOPT");
    if std::env::var_os("CARGO_FEATURE_IPOPT").is_none() {
        return;
    }
    link_ipopt();
}

#[cfg(feature = "ipopt")]
fn link_ipopt() {
    println!("cargo:rerun-if-env-changed=PKG_CONFIG_PATH");
    // Search paths only: the library itself is linked below as a dylib, and the
    // transitive libraries pkg-config lists are dependencies of that shared object.
    let library = pkg_config::Config::new()
        .atleast_version("3.11")
        .cargo_metadata(false)
        .probe("ipopt");
    match library {
        Ok(library) => {
            for path in &library.link_paths {
                println!("cargo:rustc-link-search=native={}", path.display());
            }
            println!("cargo:rustc-link-lib=dylib=ipopt");
        }
        Err(error) => panic!(
            "the `ipopt` feature needs the system IPOPT library \
             (Debian: apt-get install coinor-libipopt-dev pkg-config): {error}"
        ),
    }
}

#[cfg(not(feature = "ipopt"))]
fn link_ipopt() {}
