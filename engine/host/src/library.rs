//! Finding and opening a plugin library, and checking its descriptor before anything else.

use crate::error::HostError;
use forcelab_sdk::abi::{
    FlDescriptor, FlDescriptorFn, FlParamDecl, ABI_MAJOR, ABI_MINOR, DESCRIPTOR_SYMBOL,
};
use forcelab_sdk::DeclView;
use std::path::{Path, PathBuf};

/// Where plugin names are looked up, in order.
#[derive(Debug, Clone, Default)]
pub struct PluginSearch {
    /// Directories searched for `lib<name>.so` (or the platform's equivalent).
    pub dirs: Vec<PathBuf>,
}

impl PluginSearch {
    /// The default search: `FORCELAB_PLUGIN_PATH` (':'-separated), the scene's directory, the
    /// running executable's directory and its parent (so `target/<profile>/` is found from
    /// both the `forcelab` binary and test executables in `target/<profile>/deps/`).
    pub fn standard(scene_dir: &Path) -> Self {
        let mut dirs: Vec<PathBuf> = std::env::var_os("FORCELAB_PLUGIN_PATH")
            .map(|v| std::env::split_paths(&v).collect())
            .unwrap_or_default();
        dirs.push(scene_dir.to_path_buf());
        if let Ok(exe) = std::env::current_exe() {
            if let Some(dir) = exe.parent() {
                dirs.push(dir.to_path_buf());
                if let Some(up) = dir.parent() {
                    dirs.push(up.to_path_buf());
                }
            }
        }
        Self { dirs }
    }

    /// Resolves a scene's `plugin` value: a path is used as is (it must be a regular file: a
    /// directory, FIFO or device is named as such), a name is searched for.
    pub fn resolve(&self, plugin: &str) -> Result<PathBuf, HostError> {
        if forcelab_scene::plugin_is_path(plugin) {
            let path = PathBuf::from(plugin);
            return match forcelab_files::regular_file(&path) {
                Ok(_) => Ok(path),
                Err(forcelab_files::FileError::Io(e))
                    if e.kind() == std::io::ErrorKind::NotFound =>
                {
                    Err(HostError::NotFound {
                        name: plugin.to_string(),
                        searched: vec![path],
                    })
                }
                Err(e) => Err(HostError::LoadFailed {
                    path,
                    message: e.to_string(),
                }),
            };
        }
        let file = libloading::library_filename(plugin);
        let searched: Vec<PathBuf> = self.dirs.iter().map(|d| d.join(&file)).collect();
        searched
            .iter()
            .find(|p| p.is_file())
            .cloned()
            .ok_or(HostError::NotFound {
                name: plugin.to_string(),
                searched,
            })
    }
}

/// The dynamic loader's own reason (`invalid ELF header`, `wrong ELF class: ELFCLASS32`,
/// `libfoo.so: cannot open shared object file: ...`), without the library path it starts with
/// (the message names it already) and after libloading's bare `dlopen failed`.
fn loader_reason(path: &Path, e: &libloading::Error) -> String {
    let Some(source) = std::error::Error::source(e) else {
        return e.to_string();
    };
    let reason = source.to_string();
    let shown = path.display().to_string();
    reason
        .strip_prefix(&shown)
        .and_then(|r| r.strip_prefix(": "))
        .map_or(reason.clone(), str::to_string)
}

/// An opened plugin library whose descriptor passed the ABI checks.
pub struct PluginLibrary {
    path: PathBuf,
    descriptor: FlDescriptor,
    declared: Option<Vec<DeclView>>,
    // Keeps the code behind `descriptor`'s function pointers mapped. Declared last so it is
    // dropped after everything that could call into it.
    _library: libloading::Library,
}

impl std::fmt::Debug for PluginLibrary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PluginLibrary")
            .field("path", &self.path)
            .finish()
    }
}

/// The descriptor function's name as a C++ compiler mangles it (Itanium ABI, no
/// parameters) when the declaration lacks `extern "C"`.
const MANGLED_DESCRIPTOR_SYMBOL: &[u8] = b"_Z30forcelab_controller_descriptorv";

/// Why a library may lack the descriptor symbol: compiled as C++ without `extern "C"` (its
/// mangled name is there), or not exported at all.
fn missing_symbol_hint(library: &libloading::Library) -> String {
    // SAFETY: the symbol is only looked up, never called or read.
    let mangled = unsafe { library.get::<*const ()>(MANGLED_DESCRIPTOR_SYMBOL) }.is_ok();
    if mangled {
        "it exports the C++-mangled `_Z30forcelab_controller_descriptorv`: declare the \
         descriptor with FL_EXPORT or `extern \"C\"`"
            .into()
    } else {
        "is it a forcelab controller? In Rust: export_controller!; in C or C++: an \
         `extern \"C\"` function with default visibility"
            .into()
    }
}

impl PluginLibrary {
    /// Opens the library, finds the descriptor symbol and checks `struct_size` and the ABI
    /// version before reading any other field.
    pub fn open(path: &Path) -> Result<Self, HostError> {
        // SAFETY: loading a library runs its initialisers; forcelab plugins are trusted code
        // named by the user's scene, exactly like any dynamically linked dependency.
        let library =
            unsafe { libloading::Library::new(path) }.map_err(|e| HostError::LoadFailed {
                path: path.to_path_buf(),
                message: loader_reason(path, &e),
            })?;
        // SAFETY: the symbol's type is fixed by the ABI header (`fl_descriptor_fn`).
        let entry: FlDescriptorFn = unsafe { library.get::<FlDescriptorFn>(DESCRIPTOR_SYMBOL) }
            .map(|s| *s)
            .map_err(|_| HostError::MissingSymbol {
                path: path.to_path_buf(),
                symbol: DESCRIPTOR_SYMBOL.to_string(),
                hint: missing_symbol_hint(&library),
            })?;
        // SAFETY: the entry point takes no arguments and returns a pointer to a static
        // descriptor (or null), per the ABI.
        let raw = unsafe { entry() };
        let descriptor = read_descriptor(path, raw)?;
        let declared = read_declarations(path, &descriptor)?;
        Ok(Self {
            path: path.to_path_buf(),
            descriptor,
            declared,
            _library: library,
        })
    }

    /// The checked descriptor.
    pub fn descriptor(&self) -> &FlDescriptor {
        &self.descriptor
    }

    /// The library's path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The declared parameters (ABI 1.2), `None` when the plugin declares none (ABI 1.0/1.1,
    /// or a null table).
    pub fn declared_params(&self) -> Option<&[DeclView]> {
        self.declared.as_deref()
    }

    /// The plugin's own name and version from its descriptor.
    pub fn name_and_version(&self) -> (String, String) {
        let read = |p: *const std::ffi::c_char| {
            if p.is_null() {
                String::new()
            } else {
                // SAFETY: descriptor strings are NUL-terminated statics of the plugin, which
                // stays loaded as long as `self`.
                unsafe { std::ffi::CStr::from_ptr(p) }
                    .to_string_lossy()
                    .into_owned()
            }
        };
        (read(self.descriptor.name), read(self.descriptor.version))
    }
}

/// The ABI 1.0 part of the descriptor as raw, nullable pointers: the layout of
/// [`FlDescriptor`]'s first fields, so a plugin that leaves an entry point null is reported
/// instead of being undefined behaviour.
#[repr(C)]
#[derive(Clone, Copy)]
struct RawDescriptor {
    struct_size: u32,
    abi_major: u16,
    abi_minor: u16,
    name: *const std::ffi::c_char,
    version: *const std::ffi::c_char,
    entries: [*const std::ffi::c_void; 5],
}

/// The fields ABI 1.2 appended to the descriptor.
#[repr(C)]
#[derive(Clone, Copy)]
struct RawDescriptor12 {
    params: *const FlParamDecl,
    n_params: usize,
}

/// Size of an ABI 1.0 descriptor (1.1 did not change it).
const DESCRIPTOR_1_0_SIZE: usize = std::mem::offset_of!(FlDescriptor, params);

/// Size of an ABI 1.2 descriptor.
const DESCRIPTOR_1_2_SIZE: usize = std::mem::offset_of!(FlDescriptor, set_param);

/// Reads and checks the declared parameter table (ABI 1.2), a copy owned by the host.
fn read_declarations(path: &Path, d: &FlDescriptor) -> Result<Option<Vec<DeclView>>, HostError> {
    if d.params.is_null() {
        return Ok(None);
    }
    if d.n_params > 10_000 {
        return Err(bad_declaration(
            path,
            d.n_params,
            "n_params",
            "more than 10000",
        ));
    }
    // SAFETY: a non-null table holds n_params declarations, static in the plugin (ABI 1.2);
    // with n_params = 0 nothing is read.
    let table = unsafe { std::slice::from_raw_parts(d.params, d.n_params) };
    // SAFETY: the ABI promises NUL-terminated strings and default arrays of the stated length.
    let views: Vec<DeclView> = table.iter().map(|p| unsafe { DeclView::of(p) }).collect();
    for (i, v) in views.iter().enumerate() {
        let word = !v.name.is_empty()
            && v.name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_');
        let problem = if !word {
            Some("its name is not [A-Za-z0-9_]+".to_string())
        } else if views[..i].iter().any(|o| o.name == v.name) {
            Some("it is declared twice".to_string())
        } else if v.kind.is_none() {
            Some(format!("its kind {} is unknown", v.kind_code))
        } else {
            v.default_value()
                .and_then(|value| v.check(&value).err())
                .map(|e| format!("its default does not satisfy its own declaration: {e}"))
        };
        if let Some(problem) = problem {
            return Err(bad_declaration(path, i, &v.name, &problem));
        }
    }
    Ok(Some(views))
}

fn bad_declaration(path: &Path, index: usize, name: &str, problem: &str) -> HostError {
    HostError::BadDeclaration {
        path: path.to_path_buf(),
        index,
        name: name.to_string(),
        problem: problem.to_string(),
    }
}

const ENTRY_NAMES: [&str; 5] = ["create", "step", "reset", "destroy", "message"];

/// Validates the descriptor header, then the entry points, then converts it.
fn read_descriptor(path: &Path, raw: *const FlDescriptor) -> Result<FlDescriptor, HostError> {
    let min = DESCRIPTOR_1_0_SIZE as u32;
    let bad = |found| HostError::BadDescriptor {
        path: path.to_path_buf(),
        found,
        expected: min,
        missing: None,
    };
    if raw.is_null() {
        return Err(HostError::NullDescriptor {
            path: path.to_path_buf(),
        });
    }
    // SAFETY: the first three fields (u32, u16, u16) are common to every ABI version; they are
    // read before anything else, through a pointer the plugin returned as its descriptor.
    let (size, major, minor) = unsafe {
        let header = raw.cast::<u32>();
        let versions = raw.cast::<u8>().add(4).cast::<u16>();
        (
            header.read_unaligned(),
            versions.read_unaligned(),
            versions.add(1).read_unaligned(),
        )
    };
    if major != ABI_MAJOR || minor > ABI_MINOR {
        return Err(HostError::AbiMismatch {
            path: path.to_path_buf(),
            found_major: major,
            found_minor: minor,
            host_major: ABI_MAJOR,
            host_minor: ABI_MINOR,
        });
    }
    if size < min {
        return Err(bad(size));
    }
    // SAFETY: the checks above guarantee an ABI 1.x descriptor at least as large as 1.0's;
    // RawDescriptor has the layout of its 1.0 fields, all nullable.
    let d = unsafe { raw.cast::<RawDescriptor>().read_unaligned() };
    let covers_1_2 = minor >= 2 && size as usize >= DESCRIPTOR_1_2_SIZE;
    let covers_1_3 = minor >= 3 && size as usize >= std::mem::size_of::<FlDescriptor>();
    let ext = if covers_1_2 {
        // SAFETY: struct_size covers the 1.2 fields, which follow the 1.0 ones.
        unsafe {
            raw.cast::<u8>()
                .add(DESCRIPTOR_1_0_SIZE)
                .cast::<RawDescriptor12>()
                .read_unaligned()
        }
    } else {
        RawDescriptor12 {
            params: std::ptr::null(),
            n_params: 0,
        }
    };
    let set_param = if covers_1_3 {
        // SAFETY: struct_size covers the 1.3 field, a nullable function pointer after the 1.2
        // fields; Option<fn> has the layout of a nullable pointer.
        unsafe {
            raw.cast::<u8>()
                .add(DESCRIPTOR_1_2_SIZE)
                .cast::<Option<forcelab_sdk::abi::FlSetParamFn>>()
                .read_unaligned()
        }
    } else {
        None
    };
    if let Some(i) = d.entries.iter().position(|p| p.is_null()) {
        return Err(HostError::BadDescriptor {
            path: path.to_path_buf(),
            found: size,
            expected: min,
            missing: Some(ENTRY_NAMES[i]),
        });
    }
    // SAFETY: every entry point is non-null and, per the ABI, has the signature of its field;
    // function and data pointers have the same size on every platform forcelab supports.
    Ok(unsafe {
        FlDescriptor {
            struct_size: d.struct_size,
            abi_major: d.abi_major,
            abi_minor: d.abi_minor,
            name: d.name,
            version: d.version,
            create: std::mem::transmute::<*const std::ffi::c_void, forcelab_sdk::abi::FlCreateFn>(
                d.entries[0],
            ),
            step: std::mem::transmute::<*const std::ffi::c_void, forcelab_sdk::abi::FlStepFn>(
                d.entries[1],
            ),
            reset: std::mem::transmute::<*const std::ffi::c_void, forcelab_sdk::abi::FlResetFn>(
                d.entries[2],
            ),
            destroy: std::mem::transmute::<*const std::ffi::c_void, forcelab_sdk::abi::FlDestroyFn>(
                d.entries[3],
            ),
            message: std::mem::transmute::<*const std::ffi::c_void, forcelab_sdk::abi::FlMessageFn>(
                d.entries[4],
            ),
            params: ext.params,
            n_params: ext.n_params,
            set_param,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::mem::{offset_of, size_of};

    #[test]
    fn raw_descriptor_has_the_abi_layout() {
        assert_eq!(size_of::<RawDescriptor>(), DESCRIPTOR_1_0_SIZE);
        assert_eq!(
            DESCRIPTOR_1_0_SIZE + size_of::<RawDescriptor12>(),
            DESCRIPTOR_1_2_SIZE
        );
        assert_eq!(
            DESCRIPTOR_1_2_SIZE + size_of::<usize>(),
            size_of::<FlDescriptor>()
        );
        assert_eq!(
            offset_of!(RawDescriptor, name),
            offset_of!(FlDescriptor, name)
        );
        assert_eq!(
            offset_of!(RawDescriptor, entries),
            offset_of!(FlDescriptor, create)
        );
        assert_eq!(
            offset_of!(RawDescriptor, entries) + 4 * size_of::<usize>(),
            offset_of!(FlDescriptor, message)
        );
    }

    #[test]
    fn names_are_searched_in_order_and_reported() {
        let search = PluginSearch {
            dirs: vec![
                PathBuf::from("/nonexistent/a"),
                PathBuf::from("/nonexistent/b"),
            ],
        };
        let err = search
            .resolve("nothing_here")
            .expect_err("must not be found");
        let text = err.to_string();
        assert!(
            text.contains("/nonexistent/a/") && text.contains("/nonexistent/b/"),
            "{text}"
        );
        assert!(search.resolve("/nonexistent/x.so").is_err());
    }

    #[test]
    fn a_plugin_path_that_is_not_a_regular_file_says_what_it_is() {
        let dir = std::env::temp_dir().join(format!("forcelab-host-dir-{}.so", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let err = PluginSearch::default()
            .resolve(&dir.to_string_lossy())
            .unwrap_err();
        assert_eq!(
            err.to_string(),
            format!(
                "cannot load plugin {}: it is a directory, not a regular file",
                dir.display()
            )
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn a_file_that_is_no_library_gets_the_loaders_reason_once() {
        let path =
            std::env::temp_dir().join(format!("forcelab-host-text-{}.so", std::process::id()));
        std::fs::write(
            &path,
            "this is not an ELF file, just text long enough to be read\n".repeat(40),
        )
        .unwrap();
        let err = PluginLibrary::open(&path).unwrap_err();
        let text = err.to_string();
        let shown = path.display().to_string();
        assert!(
            text.starts_with(&format!("cannot load plugin {shown}: ")),
            "{text}"
        );
        assert!(text.contains("invalid ELF header"), "{text}");
        assert_eq!(text.matches(&shown).count(), 1, "{text}");
        std::fs::remove_file(&path).unwrap();
    }
}
