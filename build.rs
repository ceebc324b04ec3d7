//! Build script: generate the raw bindings of the project's own header
//! `vendor-headers/toppath_ipopt.h` with bindgen, as a loader of the system's libipopt at run
//! time (nothing is linked: `src/solvers/ipopt/ffi.rs` loads the library when the first Ipopt
//! solve runs), and generate the C header of the C API (`src/capi/`) with cbindgen into
//! `OUT_DIR/toppath.h`.

use std::env;
use std::path::PathBuf;

const INSTALL_HINT: &str = "install it with `make deps` (or `sudo apt-get install \
libclang-dev`)";

fn main() {
    let header = "vendor-headers/toppath_ipopt.h";
    println!("cargo:rerun-if-changed={header}");
    println!("cargo:rerun-if-changed=build.rs");

    generate_c_header();

    // bindgen loads libclang at run time and panics when it is missing: turn that into advice.
    let generated = std::panic::catch_unwind(|| {
        bindgen::Builder::default()
            .header(header)
            .allowlist_function(
                "CreateIpoptProblem|FreeIpoptProblem|AddIpopt(Str|Num|Int)Option|\
                 OpenIpoptOutputFile|SetIntermediateCallback|IpoptSolve|LSL_setMA27",
            )
            .allowlist_type(
                "ApplicationReturnStatus|AlgorithmMode|Eval_.*_CB|Intermediate_CB|IpoptProblem|\
                 UserDataPtr|Number|Index|Int|Bool|ma27[abci]d_t",
            )
            // A newtype, not a Rust enum: an unknown status value from C must not be UB.
            .newtype_enum("ApplicationReturnStatus|AlgorithmMode")
            // A struct that opens the library and resolves every function at once.
            .dynamic_library_name("IpoptLibrary")
            .dynamic_link_require_all(true)
            .layout_tests(false)
            .generate()
    });
    let bindings = match generated {
        Ok(Ok(bindings)) => bindings,
        Ok(Err(e)) => fail(&format!("bindgen could not process {header}: {e}")),
        Err(_) => fail(&format!(
            "bindgen could not load libclang to read {header}: {INSTALL_HINT}"
        )),
    };
    let out = PathBuf::from(env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    bindings
        .write_to_file(out.join("ipopt_bindings.rs"))
        .unwrap_or_else(|e| fail(&format!("cannot write the Ipopt bindings: {e}")));
}

/// Writes the C API's header to `OUT_DIR/toppath.h`, from `src/capi/` and `cbindgen.toml`.
/// The build never writes into the source tree: `tests/capi_header.rs` compares this header
/// with the committed `include/toppath.h` and, under `make header`, replaces it.
fn generate_c_header() {
    println!("cargo:rerun-if-changed=src/capi");
    println!("cargo:rerun-if-changed=cbindgen.toml");
    let out = PathBuf::from(env::var("OUT_DIR").expect("cargo sets OUT_DIR")).join("toppath.h");
    let generated = cbindgen::Config::from_file("cbindgen.toml")
        .map_err(|e| format!("cannot read cbindgen.toml: {e}"))
        .and_then(|config| {
            cbindgen::Builder::new()
                .with_config(config)
                .with_src("src/capi/mod.rs")
                .generate()
                .map_err(|e| format!("cbindgen cannot read src/capi/: {e}"))
        });
    match generated {
        Ok(bindings) => {
            bindings.write_to_file(&out);
        }
        // A syntax error in src/capi/ is reported by rustc; keep the build going to it and
        // leave a header that says why it is missing.
        Err(e) => {
            println!("cargo:warning=toppath build: {e}");
            let text = format!(
                "#error \"toppath.h was not generated: {}\"\n",
                e.replace('"', "'").replace('\n', " ")
            );
            std::fs::write(&out, text)
                .unwrap_or_else(|e| fail(&format!("cannot write {}: {e}", out.display())));
        }
    }
}

fn fail(message: &str) -> ! {
    eprintln!("\nerror: toppath build: {message}\n");
    println!("cargo:warning=toppath build: {message}");
    std::process::exit(1);
}
