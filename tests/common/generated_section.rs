//! A generated section of a doc (between `<!-- {name}:begin -->` and `<!-- {name}:end -->`)
//! must be what the code generates now; with `CORRUGATION_UPDATE_DOCS=1` it is rewritten
//! instead. Shared by the tests of every crate that generates a doc table (the FMU crates
//! include tests/common through their tests/support).

use std::path::Path;

/// Checks (or, with `CORRUGATION_UPDATE_DOCS` set, rewrites) the section `name` of the doc
/// at `path` against `generated`; panics naming the doc and the command when it is stale.
pub fn check_generated_section(path: &Path, name: &str, generated: &str) {
    let doc = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let (begin, end) = (
        format!("<!-- {name}:begin -->\n"),
        format!("<!-- {name}:end -->"),
    );
    let start = doc
        .find(&begin)
        .unwrap_or_else(|| panic!("{}: no {begin:?} marker", path.display()))
        + begin.len();
    let stop = doc
        .find(&end)
        .unwrap_or_else(|| panic!("{}: no {end:?} marker", path.display()));
    if std::env::var_os("CORRUGATION_UPDATE_DOCS").is_some() {
        let updated = format!("{}{generated}{}", &doc[..start], &doc[stop..]);
        std::fs::write(path, updated)
            .unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
        return;
    }
    assert_eq!(
        &doc[start..stop],
        generated,
        "{} is stale: run the test with CORRUGATION_UPDATE_DOCS=1",
        path.display()
    );
}
