//! The Gradescope autograder bundle: a zip with `setup.sh`, `run_autograder`, the lagrange
//! binary, the assignment and (if given) the instructor's private exercise folder, all at
//! its top level, as Gradescope's "Autograder Specifications" lay out a bundle.
//!
//! On Gradescope the bundle is unpacked into `/autograder/source` and `run_autograder` is
//! copied to `/autograder/run_autograder`; the script finds the binary either beside itself
//! or in `source/`, grades `$ROOT/submission/` with the identity from
//! `$ROOT/submission_metadata.json` and writes `$ROOT/results/results.json`, where `ROOT` is
//! `LAGRANGE_AUTOGRADER_ROOT` or `/autograder`. The grading itself is `lagrange grade`:
//! this module only packs.

use std::io::Write;
use std::path::Path;

/// `setup.sh`: nothing to install, the binary is self-contained.
pub const SETUP: &str = "#!/usr/bin/env bash\n\
# Written by `lagrange autograder`. lagrange is one self-contained binary: nothing to install.\n\
set -eu\n\
cd \"$(dirname \"${BASH_SOURCE[0]}\")\"\n\
chmod +x lagrange run_autograder\n\
./lagrange --version\n";

/// `run_autograder`: grade the upload, always leave a results.json. `@EXTRA@` becomes the
/// options that reproduce the course the bundle was built with.
const RUN: &str = r#"#!/usr/bin/env bash
# Written by `lagrange autograder`. Gradescope runs this once per submission.
set -u
ROOT="${LAGRANGE_AUTOGRADER_ROOT:-/autograder}"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# Gradescope unpacks the bundle into $ROOT/source and copies this script to $ROOT.
if [ -e "$here/lagrange" ]; then src="$here"; else src="$here/source"; fi
# An unzip that drops the execute bit (setup.sh sets it too).
[ -x "$src/lagrange" ] || chmod +x "$src/lagrange" 2>/dev/null
mkdir -p "$ROOT/results"
extra=()
if [ -d "$src/exercises" ]; then extra=(--exercises "$src/exercises"@EXTRA@); fi
"$src/lagrange" grade "$ROOT/submission" --assignment "$src/assignment.json" ${extra[@]+"${extra[@]}"} \
  --metadata "$ROOT/submission_metadata.json" --format gradescope --output "$ROOT/results/results.json"
status=$?
if [ ! -s "$ROOT/results/results.json" ]; then
  # lagrange could not run at all: tell the student, and the staff on stdout.
  echo "lagrange exited with status $status and wrote no results"
  printf '%s\n' '{"score": 0, "output": "The autograder could not grade this submission; the course staff can see why in the autograder output.", "visibility": "visible", "stdout_visibility": "hidden", "tests": []}' > "$ROOT/results/results.json"
fi
exit 0
"#;

/// The largest binary bundled (lagrange is about 10 MB).
const MAX_BINARY: u64 = 1 << 30;

/// What goes into a bundle.
pub struct Bundle<'a> {
    pub binary: &'a Path,
    /// The assignment file's text, written as `assignment.json`.
    pub assignment: &'a str,
    /// The private exercise folder's `*.json` files as (file name, contents).
    pub exercises: Vec<(String, Vec<u8>)>,
    /// Whether the folder replaces the bundled course (`--no-bundled`) rather than adding.
    pub no_bundled: bool,
}

/// The `run_autograder` script of a bundle.
pub fn run_script(no_bundled: bool) -> String {
    RUN.replace("@EXTRA@", if no_bundled { " --no-bundled" } else { "" })
}

/// Writes the bundle as a zip to `out`.
pub fn write(bundle: &Bundle, out: &Path) -> Result<(), String> {
    let binary = crate::files::read_regular(bundle.binary, MAX_BINARY)
        .map_err(|e| format!("cannot read the binary {}: {e}", bundle.binary.display()))?;
    let file =
        tempfile::NamedTempFile::new_in(out.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new(".")))
            .map_err(|e| format!("cannot write {}: {e}", out.display()))?;
    let io = |e: std::io::Error| format!("cannot write {}: {e}", out.display());
    let zipped = |e: zip::result::ZipError| format!("cannot write {}: {e}", out.display());
    let mut zip = zip::ZipWriter::new(file.reopen().map_err(io)?);
    let options = |mode: u32| {
        zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated)
            .unix_permissions(mode)
            // A fixed time: the same inputs give the same bundle.
            .last_modified_time(zip::DateTime::default())
    };
    let mut add = |name: &str, mode: u32, data: &[u8]| -> Result<(), String> {
        zip.start_file(name, options(mode)).map_err(zipped)?;
        zip.write_all(data).map_err(io)
    };
    add("setup.sh", 0o755, SETUP.as_bytes())?;
    add("run_autograder", 0o755, run_script(bundle.no_bundled).as_bytes())?;
    add("lagrange", 0o755, &binary)?;
    add("assignment.json", 0o644, bundle.assignment.as_bytes())?;
    for (name, data) in &bundle.exercises {
        add(&format!("exercises/{name}"), 0o644, data)?;
    }
    zip.finish().map_err(zipped)?;
    crate::files::publish(file, out).map_err(|e| format!("cannot write {}: {e}", out.display()))
}
