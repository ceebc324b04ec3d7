//! The committed C header `include/toppath.h` is the one cbindgen generates from `src/capi/`
//! (the build script writes it to `OUT_DIR`). With `TOPPATH_BLESS_HEADER=1` (`make header`)
//! the test writes the generated header to `include/toppath.h` instead of failing.

use std::path::Path;

const GENERATED: &str = include_str!(concat!(env!("OUT_DIR"), "/toppath.h"));

#[test]
fn committed_header_is_the_generated_one() {
    let committed_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("include/toppath.h");
    if std::env::var_os("TOPPATH_BLESS_HEADER").is_some_and(|v| v == "1") {
        std::fs::write(&committed_path, GENERATED).unwrap();
        eprintln!("wrote {}", committed_path.display());
        return;
    }
    let committed = std::fs::read_to_string(&committed_path).unwrap_or_default();
    if committed == GENERATED {
        return;
    }
    let first_difference = committed
        .lines()
        .zip(GENERATED.lines())
        .position(|(a, b)| a != b)
        .unwrap_or_else(|| committed.lines().count().min(GENERATED.lines().count()));
    let show = |text: &str| {
        text.lines()
            .skip(first_difference)
            .take(5)
            .collect::<Vec<_>>()
            .join("\n")
    };
    panic!(
        "include/toppath.h is stale (or missing): it differs from the header generated from \
         src/capi/ from line {} on.\ncommitted:\n{}\ngenerated:\n{}\nRun `make header` and commit \
         include/toppath.h.",
        first_difference + 1,
        show(&committed),
        show(GENERATED)
    );
}
