//! clap definitions. The help texts teach by example.

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

#[derive(Debug, Parser)]
#[command(
    name = "lagrange",
    version,
    about = "Study classical mechanics in the terminal, and check answers against a numeric core.",
    long_about = "Study classical mechanics in the terminal, and check answers against a numeric core.\n\n\
        Without a command, lagrange opens the study TUI on the bundled exercises. Every reference \
        answer is computed when you check, from the exercise's parameters; formula answers are \
        compared at sample points.",
    after_help = "Examples:\n  lagrange                                   open the study TUI\n  lagrange list                              every exercise with its status\n  lagrange show 8.4-double-pendulum-modes    read one exercise\n  lagrange check 2.10-eps-contract-all 6     grade one answer (exit 0 right, 1 wrong, 2 unreadable)\n  lagrange validate exercises/               check exercise files"
)]
pub struct Cli {
    #[command(flatten)]
    pub global: Global,
    #[command(subcommand)]
    pub command: Option<Command>,
}

#[derive(Debug, Args)]
pub struct Global {
    /// Add the chapters and systems of this folder to the bundled course (an instructor's
    /// private exercises may use the bundled systems); with --no-bundled, use it alone.
    #[arg(long, global = true, value_name = "DIR", env = "LAGRANGE_EXERCISES", hide_env_values = true)]
    pub exercises: Option<PathBuf>,
    /// With --exercises: the folder's course alone, without the bundled exercises.
    #[arg(long, global = true)]
    pub no_bundled: bool,
    /// Where study progress is kept [default: $XDG_DATA_HOME/lagrange/progress.json].
    #[arg(long, global = true, value_name = "PATH", env = "LAGRANGE_PROGRESS", hide_env_values = true)]
    pub progress: Option<PathBuf>,
    /// Study your own variant of every exercise (remembered in the progress file).
    #[arg(long, value_name = "NAME")]
    pub student: Option<String>,
    /// Colour in the TUI: auto (on unless NO_COLOR is set), always or never. The CLI's
    /// output is never coloured, so that it pipes cleanly.
    #[arg(long, value_enum, value_name = "WHEN", default_value = "auto")]
    pub color: crate::tui::theme::ColorChoice,
}

#[derive(Debug, Args)]
pub struct GradeArgs {
    /// A submission file, or a folder of them (every *.json inside).
    pub path: PathBuf,
    /// Grade on this assignment's exercises only, out of its points (schemas/assignment.schema.json).
    #[arg(long, short, value_name = "FILE")]
    pub assignment: Option<PathBuf>,
    /// Report format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: crate::grade::report::Format,
    /// What the messages show: verdict, feedback or values [default: the assignment's
    /// reveal, else feedback].
    #[arg(long, value_name = "LEVEL", value_parser = parse_reveal)]
    pub reveal: Option<crate::answer::Reveal>,
    /// Two files of one student: report both and grade neither, or grade the first or the
    /// latest (by submitted_at, else the file's modification time).
    #[arg(long, value_enum, default_value = "report", value_name = "HOW")]
    pub duplicates: crate::grade::Duplicates,
    /// Gradescope's submission_metadata.json: the student is users[0]'s email, sid or name
    /// (as the assignment's identity says); the files' own "student" fields are ignored.
    #[arg(long, value_name = "FILE")]
    pub metadata: Option<PathBuf>,
    /// With --format canvas: the course's Canvas gradebook export to fill in.
    #[arg(long, value_name = "CSV")]
    pub roster: Option<PathBuf>,
    /// With --format canvas: the gradebook column [default: the assignment's title].
    #[arg(long, value_name = "NAME")]
    pub column: Option<String>,
    /// Shorthand for --format json.
    #[arg(long)]
    pub json: bool,
    /// Write the report here instead of standard output.
    #[arg(long, short, value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Exit 1 when any student scores below this percentage, 0 to 100 (for CI gates).
    #[arg(long, value_name = "PCT", value_parser = parse_percent, allow_negative_numbers = true)]
    pub fail_under: Option<f64>,
    /// Threads to grade with, 1 to 64 [default: the number of cores]; the report is the same for any.
    #[arg(long, value_name = "N", value_parser = parse_jobs)]
    pub jobs: Option<usize>,
}

/// A reveal level for --reveal, by its name in assignment files.
fn parse_reveal(s: &str) -> Result<crate::answer::Reveal, String> {
    crate::answer::Reveal::ALL
        .into_iter()
        .find(|r| r.name() == s.trim())
        .ok_or_else(|| format!("'{}' is not a reveal level: verdict, feedback or values", crate::text::clean(s)))
}

/// A thread count for --jobs: 1 to 64.
fn parse_jobs(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if (1..=64).contains(&n) => Ok(n),
        _ => Err(format!("'{}' is not a thread count from 1 to 64", crate::text::clean(s))),
    }
}

/// A percentage for --fail-under: a finite number from 0 to 100 (NaN would disable the gate).
fn parse_percent(s: &str) -> Result<f64, String> {
    let v: f64 = s.trim().parse().map_err(|_| format!("'{}' is not a number", crate::text::clean(s)))?;
    if v.is_finite() && (0.0..=100.0).contains(&v) {
        Ok(v)
    } else {
        Err(format!("{} is not a percentage from 0 to 100", crate::numbers::format_number(v)))
    }
}

#[derive(Debug, Args)]
pub struct LabArgs {
    /// A preset system (see --list): pendulum, double-pendulum, bead-on-hoop, …
    pub preset: Option<String>,
    /// Your own Lagrangian, e.g. 'm l^2 dtheta^2/2 + m g l cos(theta)' (velocities are d<q>).
    #[arg(long, value_name = "L", allow_hyphen_values = true, conflicts_with = "hamiltonian")]
    pub lagrangian: Option<String>,
    /// Your own Hamiltonian in q and the momenta p_<q>, e.g. 'p_x^2/2 + x^4/4' (needs --coords).
    #[arg(long, value_name = "H", allow_hyphen_values = true)]
    pub hamiltonian: Option<String>,
    /// The coordinates of a typed formula [default: every q whose velocity dq appears].
    #[arg(long, value_name = "q1,q2", value_delimiter = ',')]
    pub coords: Option<Vec<String>>,
    /// Set a parameter, e.g. --param g=9.81 (repeatable; unset ones are 1 for typed formulas).
    #[arg(long = "param", value_name = "NAME=VALUE")]
    pub params: Vec<String>,
    /// Declare the dimension of a typed formula's parameter or coordinate, e.g.
    /// --dim 'g=L T^-2' --dim theta=1 (repeatable): the lab then checks that L is an energy.
    #[arg(long = "dim", value_name = "NAME=DIM")]
    pub dims: Vec<String>,
    /// The state to analyse: coordinates and velocities (or momenta), e.g. theta=1,dtheta=0.
    #[arg(long, value_name = "q=…,dq=…", allow_hyphen_values = true)]
    pub state: Option<String>,
    /// Look for the equilibrium near this guess (else near the state); exit 2 if there is none.
    #[arg(long, value_name = "q=…", allow_hyphen_values = true)]
    pub equilibrium: Option<String>,
    /// Integrate the equations of motion for this long and report the energy error.
    #[arg(long, value_name = "T")]
    pub evolve: Option<f64>,
    /// Draw the phase portrait (one coordinate) or the coordinates against time (needs --evolve).
    #[arg(long)]
    pub plot: bool,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
    /// List the presets.
    #[arg(long)]
    pub list: bool,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Open the study TUI (the default).
    #[command(
        after_help = "Keys: arrows or j/k move, Enter opens or submits, Esc goes back, Tab switches between the answer field and the text, h hint, s solution, p plot, / search every exercise, g/G first/last, ? help, q quit. The mouse wheel scrolls the text. The TUI reopens the exercise you had open last.\n\nWith --assignment the TUI shows only the assignment's exercises, with their points and the due date, and w writes your submission (your last answer to each).\n\nExamples:\n  lagrange study --student ada@uni.edu           your own numbers in every exercise\n  lagrange study --assignment hw1.json --student ada@uni.edu"
    )]
    Study {
        /// Study your own variant of every exercise (remembered in the progress file).
        #[arg(long, value_name = "NAME")]
        student: Option<String>,
        /// Work on this assignment: its exercises only, with points and due date.
        #[arg(long, value_name = "FILE")]
        assignment: Option<PathBuf>,
        /// Where the w key writes the submission [default: ID-submission.json, ID the assignment's].
        #[arg(long, value_name = "FILE", requires = "assignment")]
        out: Option<PathBuf>,
    },
    /// List chapters and exercises with id, title, answer kind and status.
    #[command(
        after_help = "Examples:\n  lagrange list\n  lagrange list --json | jq '.[] | select(.status != \"solved\") | .id'"
    )]
    List {
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Print one exercise as plain text: prompt, variables, answer format, hints count.
    #[command(after_help = "Example:\n  lagrange show 9.2-legendre-power")]
    Show {
        /// Exercise id, as `lagrange list` shows it.
        id: String,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Grade one answer. Exit status: 0 correct, 1 incorrect, 2 unreadable answer or unknown id.
    #[command(
        after_help = "Examples:\n  lagrange check 2.10-eps-delta 'delta(j,l) delta(k,m) - delta(j,m) delta(k,l)'\n  lagrange check 8.4-double-pendulum-frequencies '(g/l)(2-√2), (g/l)(2+√2)'\n  lagrange check 12.7-euler-omega 'θ̇ cos ψ, …' --json\n  lagrange check 9.3-legendre-abs inf --param p=3\n  lagrange check 1.3-pendulum-period-ratio 1.2 --assignment hw1.json --student ada@uni.edu\n\nQuote the answer so the shell passes it as one argument.\n\nWhat the feedback shows: for a value answer (a number, list, set, matrix, choice …) it\nnever states the correct value, nor a slip it follows from; formula answers may show the\nreference at a sample point. With --assignment the assignment's reveal decides;\n--reveal shows everything (for instructors)."
    )]
    Check {
        /// Exercise id.
        id: String,
        /// The answer, as you would type it in the TUI (may start with '-').
        #[arg(allow_hyphen_values = true)]
        answer: String,
        /// Print a JSON report (verdict, parsed form, feedback, sample points).
        #[arg(long)]
        json: bool,
        /// Override a parameter, e.g. --param beta=4 (repeatable).
        #[arg(long = "param", value_name = "NAME=VALUE")]
        params: Vec<String>,
        /// Check against this student's variant.
        #[arg(long, value_name = "ID")]
        student: Option<String>,
        /// Show what this assignment's reveal allows (and check its variants).
        #[arg(long, value_name = "FILE")]
        assignment: Option<PathBuf>,
        /// Show everything, the correct values included (for instructors).
        #[arg(long)]
        reveal: bool,
    },
    /// Grade a submission file or a folder of them, each against the student's own variant.
    #[command(
        after_help = "A submission: {\"student\": \"ada@uni.edu\", \"course_version\": \"2\", \"answers\": {\"2.10-eps-contract-all\": \"6\", ...}}\n(schema: schemas/submission.schema.json; `lagrange submit` writes them)\n\nExamples:\n  lagrange grade ada.json\n  lagrange grade submissions/ --assignment hw1.json\n  lagrange grade submissions/ --assignment hw1.json --format canvas --roster export.csv > canvas.csv\n  lagrange grade submissions/ --format junit --output grades.xml\n  lagrange grade submissions/ --format csv > gradebook.csv\n  lagrange grade submissions/ --fail-under 50\n\nWithout --assignment every answered exercise is graded, out of the whole course.\nA report is written while the class is graded, in file-name order, the same for any --jobs.\n\nExit status: 0 graded (whatever the scores), 1 some entries could not be graded, two files\nof one student (--duplicates report), or a student is below --fail-under, 2 usage errors."
    )]
    Grade(GradeArgs),
    /// Print one student's variant of an exercise (their own parameter values).
    #[command(
        after_help = "Examples:\n  lagrange variant 9.2-legendre-power --student ada\n  lagrange variant 13.2-unstable-axis --student 's1234567' --json\n\nThe variant depends only on the course version, the student and the exercise id."
    )]
    Variant {
        /// Exercise id.
        id: String,
        /// Student name or id, as it appears in their submission.
        #[arg(long)]
        student: String,
        /// Course version the variant belongs to [default: the course's, from course.json].
        #[arg(long, value_name = "VERSION")]
        course_version: Option<String>,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// The answer key: the core's reference for an exercise and a variant (or the course).
    #[command(
        after_help = "Examples:\n  lagrange key 8.4-double-pendulum-frequencies\n  lagrange key 9.2-legendre-power --param beta=4\n  lagrange key 13.2-flip-interval --student ada --json\n  lagrange key --student ada            the whole course, ada's variants\n\nNumbers, lists, sets, directions, matrices and choices print their value. Formula, index\nand other exercises with variables print the reference at the sample points the checker\nuses, with the worked solution's last line. Every value is computed now, by the core."
    )]
    Key {
        /// Exercise id; omit for the whole course.
        id: Option<String>,
        /// Override a parameter, e.g. --param beta=4 (repeatable).
        #[arg(long = "param", value_name = "NAME=VALUE")]
        params: Vec<String>,
        /// The student whose variant to key (default: the exercise's default numbers).
        #[arg(long)]
        student: Option<String>,
        /// Course version the variant belongs to [default: the course's, from course.json].
        #[arg(long, value_name = "VERSION")]
        course_version: Option<String>,
        /// Print JSON: {"id", "params", "kind", "reference"} per exercise.
        #[arg(long)]
        json: bool,
    },
    /// Class statistics of an assignment: per exercise submitted, correct, mean score and
    /// the most frequent wrong answers; the score distribution.
    #[command(
        after_help = "Examples:\n  lagrange stats submissions/ --assignment hw1.json\n  lagrange stats submissions/ --assignment hw1.json --json | jq '.exercises[] | {id, correct}'"
    )]
    Stats {
        /// A submission file, or a folder of them.
        path: PathBuf,
        /// The assignment graded [default: every answered exercise of the course].
        #[arg(long, short, value_name = "FILE")]
        assignment: Option<PathBuf>,
        /// Print JSON: {"exercises": [{"id", "submitted", "correct", "mean_score", "common_wrong": […]}, …]}.
        #[arg(long)]
        json: bool,
        /// Two files of one student (see `grade --help`).
        #[arg(long, value_enum, default_value = "report", value_name = "HOW")]
        duplicates: crate::grade::Duplicates,
        /// Threads to grade with, 1 to 64 [default: the number of cores].
        #[arg(long, value_name = "N", value_parser = parse_jobs)]
        jobs: Option<usize>,
    },
    /// An assignment as one student gets it: each exercise with their numbers, how to answer,
    /// the points; no hints, no solutions.
    #[command(
        after_help = "Examples:\n  lagrange handout hw1.json --student ada@uni.edu\n  lagrange handout hw1.json --student ada@uni.edu --format markdown > ada.md\n  lagrange handout hw1.json --roster export.csv --out handouts/     one file per student"
    )]
    Handout {
        /// The assignment file.
        assignment: PathBuf,
        /// The student (their email, sid or name, as the assignment's identity says).
        #[arg(long, value_name = "ID", required_unless_present = "roster", conflicts_with = "roster")]
        student: Option<String>,
        /// A roster (a Canvas gradebook export, or a CSV with an email, sid or name column):
        /// one handout per student, written into --out.
        #[arg(long, value_name = "CSV", requires = "out")]
        roster: Option<PathBuf>,
        /// The folder --roster writes into (created if needed).
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// text or markdown.
        #[arg(long, value_enum, default_value = "text")]
        format: HandoutFormat,
    },
    /// Write a submission of an assignment from your progress: the last answer you gave to
    /// each of its exercises in the TUI.
    #[command(
        after_help = "Examples:\n  lagrange submit hw1.json --student ada@uni.edu --out ada.json\n  lagrange submit hw1.json --progress ~/hw1-progress.json --out ada.json\n\nUpload the file it writes (to Gradescope, or wherever your instructor collects them)."
    )]
    Submit {
        /// The assignment file.
        assignment: PathBuf,
        /// The student whose variants the answers were given for [default: the progress file's].
        #[arg(long, value_name = "ID")]
        student: Option<String>,
        /// The submission file to write [default: ID-submission.json, ID the assignment's].
        #[arg(long, short, value_name = "FILE")]
        out: Option<PathBuf>,
    },
    /// Build a Gradescope autograder bundle: setup.sh, run_autograder, this lagrange and the
    /// assignment (and --exercises DIR) in one zip to upload.
    #[command(
        after_help = "Examples:\n  lagrange autograder hw1.json --out autograder.zip\n  lagrange autograder hw1.json --exercises private/ --out autograder.zip\n\nOn Gradescope, run_autograder grades the uploaded file with the identity Gradescope gives\n(submission_metadata.json), not the file's own \"student\" field, and writes\nresults/results.json. The binary must run on Gradescope's image: build it there, or pass a\nstatically linked one with --binary."
    )]
    Autograder {
        /// The assignment file.
        assignment: PathBuf,
        /// The zip to write.
        #[arg(long, short, value_name = "ZIP", default_value = "autograder.zip")]
        out: PathBuf,
        /// The lagrange binary to bundle [default: this one].
        #[arg(long, value_name = "PATH")]
        binary: Option<PathBuf>,
    },
    /// Draw a plot in plain characters: phase portraits, orbits, modes, transforms.
    #[command(
        after_help = "Examples:\n  lagrange plot                                  list the plots and their parameters\n  lagrange plot pendulum\n  lagrange plot pendulum --param theta0=3 --param p0=0 --width 120 --height 40\n  lagrange plot rigid-body --unicode\n  lagrange plot double-pendulum --results       the mode frequencies and shapes too\n\n--width and --height bound the whole output, title and legend included. Without --results a plot\nshows the dynamics but no title or legend that states an exercise's result (a frequency, a\nverdict, an identity), as the TUI does before a first attempt."
    )]
    Plot {
        /// Which plot; omit to list them.
        name: Option<String>,
        /// Set a parameter, e.g. --param g=9.81 (repeatable).
        #[arg(long = "param", value_name = "NAME=VALUE")]
        params: Vec<String>,
        /// Columns of output (at least 40).
        #[arg(long, default_value_t = 80)]
        width: usize,
        /// Lines of output (at least 12).
        #[arg(long, default_value_t = 24)]
        height: usize,
        /// Braille dots and box-drawing characters instead of plain ASCII.
        #[arg(long)]
        unicode: bool,
        /// Also state the results in titles and legends (frequencies, verdicts, identities):
        /// what the TUI shows after a first attempt or with the solution.
        #[arg(long)]
        results: bool,
    },
    /// The Lagrangian lab: analyse a system at a state (accelerations, momenta, energy,
    /// cyclic coordinates, equilibrium and normal modes, Hamiltonian), optionally integrated.
    #[command(
        after_help = "Examples:\n  lagrange lab --list\n  lagrange lab double-pendulum --state theta1=0.3,theta2=-0.2\n  lagrange lab bead-on-hoop --equilibrium theta=1 --param Omega=8\n  lagrange lab pendulum --evolve 100 --plot\n  lagrange lab --lagrangian 'm l^2 dtheta^2/2 + m g l cos(theta)' --param g=9.81 --json\n  lagrange lab --hamiltonian 'p_x^2/2 + x^4/4' --coords x --state x=1,p_x=0 --evolve 20\n\nExit status: 0 analysed, 2 the system or the state could not be read, the mass matrix is singular, a value is not finite, there is no equilibrium near --equilibrium, or the integration stopped before T (the analysis is still printed, with the reason)."
    )]
    Lab(LabArgs),
    /// Check exercise files and report every problem with file and exercise id.
    #[command(
        after_help = "Examples:\n  lagrange validate              the bundled exercises\n  lagrange validate exercises/   a folder of chapter files\n  lagrange validate --models     list the reference models an exercise can name\n\nExit status: 0 no problems, 1 problems found, 2 the folder could not be read."
    )]
    Validate {
        /// Folder of chapter files [default: the bundled exercises, or --exercises].
        dir: Option<PathBuf>,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
        /// List the reference models with their inputs instead.
        #[arg(long)]
        models: bool,
    },
    /// Print a shell completion script (for bash, zsh, fish or powershell).
    #[command(
        after_help = "Install (then open a new shell):\n  bash:        lagrange completions bash > ~/.local/share/bash-completion/completions/lagrange\n  zsh:         lagrange completions zsh > ~/.zfunc/_lagrange   (with fpath+=~/.zfunc before compinit)\n  fish:        lagrange completions fish > ~/.config/fish/completions/lagrange.fish\n  powershell:  lagrange completions powershell >> $PROFILE"
    )]
    Completions {
        /// The shell to complete for.
        shell: clap_complete::Shell,
    },
    /// Print the manual page (roff).
    #[command(
        after_help = "Install:\n  mkdir -p ~/.local/share/man/man1 && lagrange man > ~/.local/share/man/man1/lagrange.1\n  man lagrange"
    )]
    Man,
}

/// How a handout is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum HandoutFormat {
    Text,
    Markdown,
}
