//! `forcelab new-controller NAME --lang rust|c|cpp [--dir DIR]`: a new controller plugin
//! project that builds and runs as generated.
//!
//! Every project holds the plugin source (a gravity-compensated joint PD that holds the DD Arm
//! II at its start pose, with declared parameters and one log channel), a `scene.toml` that
//! runs it for 1 s, a copy of the DD Arm II URDF in `robot/` (so the scene's relative paths
//! resolve from any working directory), a README and a `.gitignore`; a Rust project a cdylib
//! crate on this checkout's SDK, a C or C++ project the headers, a Makefile and a
//! CMakeLists.txt. The texts are the files under `engine/cli/templates/new_controller/`, the
//! headers, the URDF and the C++ example plugin, compiled into the binary.
//!
//! The bundled example plugins are what this command writes plus a law of their own: the Rust
//! and C templates mark their control law with `<law>` … `</law>` comments, and
//! `controllers/joint_pd/src/lib.rs` and `controllers/c_joint_pd/c_joint_pd.c` are the
//! templates rendered with their names, each law region replaced (the C++ project's source is
//! `controllers/cpp_joint_pd/cpp_joint_pd.cpp` itself, renamed). `tests/tests/new_controller.rs`
//! regenerates each with the example's name and compares every line outside the law regions.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;

/// Arguments of `forcelab new-controller`.
#[derive(Debug, clap::Args)]
pub struct NewControllerArgs {
    /// Plugin name, matching `[a-z][a-z0-9_]*`: the library is libNAME.so.
    pub name: String,
    /// Language of the plugin.
    #[arg(long, value_enum)]
    pub lang: Lang,
    /// Project directory, created; it must not exist or be empty (default: ./NAME).
    #[arg(long)]
    pub dir: Option<PathBuf>,
}

/// The language of a generated plugin.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Lang {
    /// A cdylib crate on forcelab-sdk (cargo).
    Rust,
    /// C99 on forcelab_controller.h (make or CMake).
    C,
    /// C++17 on forcelab_controller.hpp (make or CMake).
    Cpp,
}

impl Lang {
    /// How the language is written in prose and on the command line.
    fn names(self) -> (&'static str, &'static str) {
        match self {
            Self::Rust => ("Rust", "rust"),
            Self::C => ("C", "c"),
            Self::Cpp => ("C++", "cpp"),
        }
    }
}

/// Exit status of bad input (a bad name, a directory in the way), as for scenes.
const EXIT_BAD_INPUT: u8 = 2;

/// Why a project was not generated.
#[derive(Debug)]
enum Failure {
    /// The name or the directory cannot be used (exit status 2).
    BadInput(String),
    /// A file could not be written (exit status 1).
    Io(anyhow::Error),
}

impl From<anyhow::Error> for Failure {
    fn from(e: anyhow::Error) -> Self {
        Self::Io(e)
    }
}

const SCENE: &str = include_str!("../templates/new_controller/scene.toml");
const README: &str = include_str!("../templates/new_controller/README.md");
const GITIGNORE: &str = include_str!("../templates/new_controller/gitignore");
const MAKEFILE: &str = include_str!("../templates/new_controller/Makefile");
const CMAKELISTS: &str = include_str!("../templates/new_controller/CMakeLists.txt");
const NATIVE_BUILD: &str = include_str!("../templates/new_controller/native_build.md");
const RUST_CARGO: &str = include_str!("../templates/new_controller/rust/Cargo.toml");
const RUST_LIB: &str = include_str!("../templates/new_controller/rust/lib.rs");
const RUST_BUILD: &str = include_str!("../templates/new_controller/rust/build.md");
const C_PLUGIN: &str = include_str!("../templates/new_controller/c/plugin.c");
/// The C++ project's source is the bundled example plugin, renamed.
const CPP_PLUGIN: &str = include_str!("../../../controllers/cpp_joint_pd/cpp_joint_pd.cpp");
const CPP_EXAMPLE_NAME: &str = "cpp_joint_pd";
const HEADER: &str = include_str!("../../../controllers/include/forcelab_controller.h");
const HEADER_CPP: &str = include_str!("../../../controllers/include/forcelab_controller.hpp");
const URDF: &str = include_str!("../../../robots/dd_arm_ii/dd_arm_ii.urdf");

/// Runs `forcelab new-controller`: exit status 0, 2 for bad input, 1 when writing fails.
pub fn main(args: &NewControllerArgs) -> ExitCode {
    match generate(args) {
        Ok(dir) => {
            let build = match args.lang {
                Lang::Rust => "cargo build --release",
                Lang::C | Lang::Cpp => "make",
            };
            let lang = args.lang.names().0;
            say!("created {} ({lang} plugin `{}`)", dir.display(), args.name);
            say!(
                "build and run it: cd {} && {build} && forcelab run scene.toml",
                dir.display()
            );
            ExitCode::SUCCESS
        }
        Err(Failure::BadInput(message)) => {
            eprintln!("error: {message}");
            ExitCode::from(EXIT_BAD_INPUT)
        }
        Err(Failure::Io(e)) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

/// Checks the arguments and writes the project; returns its directory.
fn generate(args: &NewControllerArgs) -> Result<PathBuf, Failure> {
    check_name(&args.name, args.lang).map_err(Failure::BadInput)?;
    let dir = args
        .dir
        .clone()
        .unwrap_or_else(|| PathBuf::from(&args.name));
    let dir = std::path::absolute(&dir).unwrap_or(dir);
    check_dir(&dir)?;
    let files = project_files(&args.name, args.lang, &dir, &checkout());
    for (relative, text) in &files {
        let path = dir.join(relative);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent)
                .with_context(|| format!("cannot create {}", parent.display()))?;
        }
        std::fs::write(&path, text).with_context(|| format!("cannot write {}", path.display()))?;
    }
    if args.lang == Lang::Rust && !checkout().join("controllers/sdk/Cargo.toml").is_file() {
        eprintln!(
            "warning: the forcelab checkout this binary was built from ({}) has no controllers/sdk: point forcelab-sdk in {} at a forcelab checkout's controllers/sdk",
            checkout().display(),
            dir.join("Cargo.toml").display()
        );
    }
    Ok(dir)
}

/// The forcelab checkout this binary was built from (two levels above engine/cli).
fn checkout() -> PathBuf {
    let cli = Path::new(env!("CARGO_MANIFEST_DIR"));
    cli.ancestors()
        .nth(2)
        .map_or_else(|| cli.to_path_buf(), Path::to_path_buf)
}

/// Rust keywords and the crates every Rust program links: not usable as a crate name.
const RUST_RESERVED: [&str; 42] = [
    "as",
    "async",
    "await",
    "break",
    "const",
    "continue",
    "crate",
    "dyn",
    "else",
    "enum",
    "extern",
    "false",
    "fn",
    "for",
    "if",
    "impl",
    "in",
    "let",
    "loop",
    "match",
    "mod",
    "move",
    "mut",
    "pub",
    "ref",
    "return",
    "self",
    "static",
    "struct",
    "super",
    "trait",
    "true",
    "type",
    "unsafe",
    "use",
    "where",
    "while",
    "core",
    "std",
    "alloc",
    "test",
    "proc_macro",
];

/// A plugin name is `[a-z][a-z0-9_]*` (at most 64 bytes), and for Rust not a keyword.
fn check_name(name: &str, lang: Lang) -> Result<(), String> {
    let mut chars = name.chars();
    let valid = chars.next().is_some_and(|c| c.is_ascii_lowercase())
        && chars.all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
        && name.len() <= 64;
    if !valid {
        return Err(format!(
            "invalid controller name `{name}`: it must match [a-z][a-z0-9_]* (at most 64 characters), e.g. `my_pd`; the library is lib<name>.so"
        ));
    }
    if lang == Lang::Rust && RUST_RESERVED.contains(&name) {
        return Err(format!(
            "invalid controller name `{name}`: a Rust keyword or standard crate cannot name a crate"
        ));
    }
    Ok(())
}

/// Refuses a path that is a file or a non-empty directory.
fn check_dir(dir: &Path) -> Result<(), Failure> {
    let entries = match std::fs::read_dir(dir) {
        Ok(entries) => entries,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(_) if dir.exists() && !dir.is_dir() => {
            return Err(Failure::BadInput(format!(
                "{} exists and is not a directory: choose another --dir",
                dir.display()
            )))
        }
        Err(e) => {
            return Err(Failure::Io(
                anyhow::Error::new(e).context(format!("cannot read {}", dir.display())),
            ))
        }
    };
    if entries.count() > 0 {
        return Err(Failure::BadInput(format!(
            "{} exists and is not empty: refusing to overwrite it (choose another --dir, or remove it)",
            dir.display()
        )));
    }
    Ok(())
}

/// `text` with every `{{key}}` of `vars` replaced by its value.
fn render(text: &str, vars: &[(&str, &str)]) -> String {
    vars.iter().fold(text.to_owned(), |text, (key, value)| {
        text.replace(&format!("{{{{{key}}}}}"), value)
    })
}

/// A TOML basic string holding `text`.
fn toml_string(text: &str) -> String {
    let mut out = String::from("\"");
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => out.push_str(&format!("\\u{:04X}", u32::from(c))),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// The language's parts: source file, plugin path in the scene, build text of the README,
/// what the README says of the law's markers and of extra parameters, and its own files
/// (relative path, text).
struct LangParts {
    source: String,
    plugin: String,
    build: String,
    law_markers: String,
    extra_params: &'static str,
    files: Vec<(PathBuf, String)>,
}

/// What the README says of the `<law>` markers of a template whose bundled example is
/// `example` (a path in the checkout).
fn law_markers(checkout: &Path, example: &str) -> String {
    format!(
        " and the other regions between\n  `<law>` and `</law>` comments (the lines outside them are the template's frame, shared\n  with forcelab's example plugin {})",
        checkout.join(example).display()
    )
}

fn library_file(name: &str) -> String {
    format!(
        "{}{name}{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    )
}

fn rust_parts(name: &str, checkout: &Path) -> LangParts {
    let sdk = checkout.join("controllers/sdk");
    let sdk_text = sdk.display().to_string();
    let vars = [
        ("name", name),
        ("sdk_path", &toml_string(&sdk_text)),
        ("sdk_dir", &sdk_text),
    ];
    LangParts {
        source: "src/lib.rs".to_owned(),
        plugin: format!("target/release/{}", library_file(name)),
        build: render(RUST_BUILD, &vars),
        law_markers: law_markers(checkout, "controllers/joint_pd/src/lib.rs"),
        extra_params: "",
        files: vec![
            ("Cargo.toml".into(), render(RUST_CARGO, &vars)),
            ("src/lib.rs".into(), render(RUST_LIB, &vars)),
        ],
    }
}

/// A C or C++ project: the source, the headers, a Makefile and a CMakeLists.txt.
fn native_parts(name: &str, lang: Lang, checkout: &Path) -> LangParts {
    let cpp = lang == Lang::Cpp;
    let source = format!("{name}.{}", if cpp { "cpp" } else { "c" });
    let link_libm = format!("\ntarget_link_libraries({name} PRIVATE m)");
    let vars = [
        ("name", name),
        ("source", source.as_str()),
        ("compiler", if cpp { "CXX" } else { "CC" }),
        ("default_compiler", if cpp { "c++" } else { "cc" }),
        ("flags_var", if cpp { "CXXFLAGS" } else { "CFLAGS" }),
        ("std", if cpp { "-std=c++17" } else { "-std=c99" }),
        ("libs", if cpp { "" } else { " -lm" }),
        ("cmake_lang", if cpp { "CXX" } else { "C" }),
        ("cmake_std", if cpp { "17" } else { "99" }),
        ("cmake_libs", if cpp { "" } else { link_libm.as_str() }),
        (
            "headers",
            if cpp {
                "s (`forcelab_controller.h`, the C ABI, and `forcelab_controller.hpp`, the C++ helper)"
            } else {
                " `forcelab_controller.h`"
            },
        ),
    ];
    let plugin_source = if cpp {
        CPP_PLUGIN.replace(CPP_EXAMPLE_NAME, name)
    } else {
        render(C_PLUGIN, &vars)
    };
    let mut files = vec![
        (PathBuf::from(&source), plugin_source),
        ("include/forcelab_controller.h".into(), HEADER.to_owned()),
        ("Makefile".into(), render(MAKEFILE, &vars)),
        ("CMakeLists.txt".into(), render(CMAKELISTS, &vars)),
    ];
    if cpp {
        files.push((
            "include/forcelab_controller.hpp".into(),
            HEADER_CPP.to_owned(),
        ));
    }
    LangParts {
        plugin: format!("build/{}", library_file(name)),
        build: render(NATIVE_BUILD, &vars),
        law_markers: if cpp {
            String::new()
        } else {
            law_markers(checkout, "controllers/c_joint_pd/c_joint_pd.c")
        },
        extra_params: if cpp {
            ", `fail_at_tick` (a test hook: step throws a `std::runtime_error` at that tick, which ends the run with its `what()`)"
        } else {
            ""
        },
        source,
        files,
    }
}

/// Every file of the project (path relative to `dir`, text).
fn project_files(name: &str, lang: Lang, dir: &Path, checkout: &Path) -> Vec<(PathBuf, String)> {
    let parts = match lang {
        Lang::Rust => rust_parts(name, checkout),
        Lang::C | Lang::Cpp => native_parts(name, lang, checkout),
    };
    let (lang_name, lang_arg) = lang.names();
    let checkout_text = checkout.display().to_string();
    let scene_path = dir.join("scene.toml").display().to_string();
    let vars = [
        ("name", name),
        ("lang", lang_name),
        ("lang_arg", lang_arg),
        ("plugin", &parts.plugin),
        ("source", &parts.source),
        ("build", &parts.build),
        ("law_markers", &parts.law_markers),
        ("extra_params", parts.extra_params),
        ("checkout", &checkout_text),
        ("scene_path", &scene_path),
    ];
    let mut files = parts.files;
    files.extend([
        ("scene.toml".into(), render(SCENE, &vars)),
        ("README.md".into(), render(README, &vars)),
        (".gitignore".into(), GITIGNORE.to_owned()),
        ("robot/dd_arm_ii.urdf".into(), URDF.to_owned()),
    ]);
    files
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Whether `text` has a `{{key}}` placeholder left (C++ brace initialisers are not one).
    fn has_placeholder(text: &str) -> bool {
        text.split("{{").skip(1).any(|rest| {
            rest.split_once("}}").is_some_and(|(key, _)| {
                !key.is_empty() && key.chars().all(|c| c.is_ascii_lowercase() || c == '_')
            })
        })
    }

    #[test]
    fn placeholders_are_found() {
        assert!(has_placeholder("a {{name}} b") && !has_placeholder("return {{\"q\", \"rad\"}};"));
    }

    #[test]
    fn names_must_be_lowercase_identifiers() {
        for good in ["my_pd", "a", "pd2", "x_1_"] {
            assert!(check_name(good, Lang::C).is_ok(), "{good}");
        }
        for bad in ["", "MyPd", "1pd", "_pd", "my-pd", "pd.so", "../pd", "pé"] {
            let e = check_name(bad, Lang::Cpp).expect_err(bad);
            assert!(e.contains("[a-z][a-z0-9_]*"), "{e}");
        }
        assert!(check_name(&"a".repeat(65), Lang::C).is_err());
        assert!(check_name("fn", Lang::Rust).is_err());
        assert!(check_name("fn", Lang::C).is_ok());
    }

    #[test]
    fn every_placeholder_is_filled_and_the_name_is_everywhere() {
        let checkout = Path::new("/opt/forcelab \"checkout\"");
        for lang in [Lang::Rust, Lang::C, Lang::Cpp] {
            let files = project_files("my_pd", lang, Path::new("proj"), checkout);
            for (path, text) in &files {
                assert!(
                    !has_placeholder(text),
                    "{lang:?} {}: unfilled placeholder",
                    path.display()
                );
                assert!(
                    !text.contains(CPP_EXAMPLE_NAME),
                    "{lang:?} {}: the example's name is left",
                    path.display()
                );
            }
            let get = |name: &str| {
                files
                    .iter()
                    .find(|(p, _)| p == Path::new(name))
                    .map(|(_, t)| t.as_str())
                    .unwrap_or_else(|| panic!("{lang:?}: no {name}"))
            };
            let scene: toml::Table = get("scene.toml").parse().expect("scene is TOML");
            let plugin = scene["controller"]["plugin"].as_str().expect("plugin");
            assert!(plugin.ends_with("libmy_pd.so"), "{plugin}");
            assert_eq!(
                scene["robot"]["urdf"].as_str(),
                Some("robot/dd_arm_ii.urdf")
            );
            assert!(get("README.md").contains("/opt/forcelab \"checkout\"/controllers/README.md"));
            assert_eq!(get(".gitignore"), GITIGNORE);
        }
        let files = project_files("my_pd", Lang::Rust, Path::new("proj"), checkout);
        let cargo: toml::Table = files[0].1.parse().expect("Cargo.toml is TOML");
        assert_eq!(
            cargo["dependencies"]["forcelab-sdk"]["path"].as_str(),
            Some("/opt/forcelab \"checkout\"/controllers/sdk")
        );
        assert!(cargo.contains_key("workspace"));
    }

    #[test]
    fn a_non_empty_directory_or_a_file_is_refused() {
        let base = std::env::temp_dir().join(format!("forcelab-new-ctl-{}", std::process::id()));
        std::fs::create_dir_all(base.join("full")).expect("dir");
        std::fs::write(base.join("full/x"), "x").expect("file");
        std::fs::create_dir_all(base.join("empty")).expect("dir");
        assert!(check_dir(&base.join("empty")).is_ok());
        assert!(check_dir(&base.join("absent")).is_ok());
        for refused in ["full", "full/x"] {
            match check_dir(&base.join(refused)) {
                Err(Failure::BadInput(m)) => assert!(m.contains(refused), "{m}"),
                other => panic!("{refused}: {other:?}"),
            }
        }
        let _ = std::fs::remove_dir_all(&base);
    }
}
