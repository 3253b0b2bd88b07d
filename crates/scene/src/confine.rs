//! Confined file references: what a file may make illume read.
//!
//! Every file is treated as written by a stranger. A file that names another file (a glTF
//! buffer `uri`, an OBJ `mtllib`, a scene file's `mesh` or `environment`) may only name a
//! **regular file inside its own folder** (the folder the referring file is in, and the
//! folders below it):
//!
//! - the reference is a relative path: an absolute path, or a URI with a scheme
//!   (`file:`, `http:`), is refused;
//! - after joining it to the referring file's folder and resolving every `..` and symbolic
//!   link, it must still lie inside that folder;
//! - it must be a regular file: a device (`/dev/zero`), a FIFO, a socket or a folder is
//!   refused. The file is opened without blocking (`O_NONBLOCK`), so a FIFO cannot stall the
//!   load, and checked again on the open handle, so nothing swapped in between is read;
//! - it is read with a size limit: a glTF buffer at most its declared `byteLength` (and a
//!   shorter file is refused before it is read), other files at most [`MAX_REFERENCED`]
//!   bytes.
//!
//! The files a user names on the command line (INPUT, `--mesh`, `--environment`) are the
//! user's own choice and are not confined, but they too must be regular files. A user who
//! trusts a file can lift the folder rule (not the others) for one run with
//! `--allow-outside` ([`set_allow_outside`]).
//!
//! Error messages name the reference as written and the referring file, never any byte of
//! the file referred to.

use std::fs::File;
use std::io::Read;
use std::path::{Component, Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

/// The most bytes read from a referenced file that declares no length (an MTL library, a
/// mesh or an environment image named by a scene file): 1 GiB.
pub const MAX_REFERENCED: u64 = 1 << 30;

static ALLOW_OUTSIDE: AtomicBool = AtomicBool::new(false);

/// Lets files refer to files outside their folder (absolute paths, `..`, links that lead
/// out) for the rest of the process: the command line's `--allow-outside`, set once at
/// start-up. Devices, FIFOs and folders stay refused, and the size limits stay.
pub fn set_allow_outside(allow: bool) {
    ALLOW_OUTSIDE.store(allow, Ordering::Relaxed);
}

/// Whether [`set_allow_outside`] lifted the folder rule.
pub fn outside_allowed() -> bool {
    ALLOW_OUTSIDE.load(Ordering::Relaxed)
}

/// The folder a file's references are relative to (`.` for a bare file name).
pub fn folder_of(file: &Path) -> &Path {
    match file.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// Resolves `reference`, written in a file in folder `base`, to the file it names, checking
/// the folder rule (see the module). The error is a message about the reference, without
/// any of the file's contents.
pub fn resolve(base: &Path, reference: &str) -> Result<PathBuf, String> {
    if reference.is_empty() {
        return Err("names no file (the path is empty)".into());
    }
    if reference.contains('\0') {
        return Err(format!("'{}' is not a file name (it contains a NUL byte)", reference.escape_default()));
    }
    let base = if base.as_os_str().is_empty() { Path::new(".") } else { base };
    let relative = Path::new(reference);
    let outside = outside_allowed();
    let absolute = relative.has_root() || relative.components().any(|c| matches!(c, Component::Prefix(_)));
    if absolute && !outside {
        return Err(format!(
            "'{reference}' is an absolute path; a file may only refer to files in its own folder \
             (or pass --allow-outside)"
        ));
    }
    let joined = base.join(relative);
    let resolved = std::fs::canonicalize(&joined).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => format!("'{reference}': no such file"),
        _ => format!("'{reference}': cannot be opened: {e}"),
    })?;
    if !outside {
        let root = std::fs::canonicalize(base)
            .map_err(|e| format!("the folder {} cannot be resolved: {e}", base.display()))?;
        if !resolved.starts_with(&root) {
            return Err(format!(
                "'{reference}' lies outside the folder of the file that names it (after \
                 resolving '..' and links); a file may only refer to files in its own folder \
                 (or pass --allow-outside)"
            ));
        }
    }
    Ok(resolved)
}

/// Opens `path` for reading if it is a regular file, without blocking on a FIFO and
/// without following a link in its last component when `no_follow` (for resolved paths).
pub fn open_regular(path: &Path, no_follow: bool) -> Result<File, String> {
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        let mut flags = libc::O_NONBLOCK | libc::O_NOCTTY;
        if no_follow {
            flags |= libc::O_NOFOLLOW;
        }
        options.custom_flags(flags);
    }
    #[cfg(not(unix))]
    let _ = no_follow;
    // A folder, a device or a FIFO is refused before it is opened where the type shows.
    if let Ok(m) = std::fs::metadata(path) {
        if !m.is_file() {
            return Err(not_regular(&m));
        }
    }
    let file = options.open(path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => "no such file".to_string(),
        std::io::ErrorKind::PermissionDenied => "permission denied".to_string(),
        _ => format!("cannot be opened: {e}"),
    })?;
    // And checked on the handle: what was opened is what is read.
    let m = file.metadata().map_err(|e| format!("cannot be read: {e}"))?;
    if !m.is_file() {
        return Err(not_regular(&m));
    }
    Ok(file)
}

fn not_regular(m: &std::fs::Metadata) -> String {
    let kind = if m.is_dir() {
        "a folder"
    } else {
        #[cfg(unix)]
        {
            use std::os::unix::fs::FileTypeExt;
            let t = m.file_type();
            if t.is_fifo() {
                "a FIFO (named pipe)"
            } else if t.is_char_device() || t.is_block_device() {
                "a device"
            } else if t.is_socket() {
                "a socket"
            } else {
                "not a regular file"
            }
        }
        #[cfg(not(unix))]
        {
            "not a regular file"
        }
    };
    format!("it is {kind}, not a regular file")
}

/// Reads the regular file at `path`, at most `limit` bytes: a longer file is an error
/// (`what` names the limit in it). The file is read through a limit of `limit + 1` bytes, so
/// a file that grows while read cannot eat memory either.
pub fn read_limited(path: &Path, limit: u64, no_follow: bool, what: &str) -> Result<Vec<u8>, String> {
    let file = open_regular(path, no_follow)?;
    let len = file.metadata().map(|m| m.len()).unwrap_or(0);
    if len > limit {
        return Err(format!("it holds {len} bytes, more than {what} ({limit} bytes)"));
    }
    let mut bytes = Vec::with_capacity(len as usize);
    file.take(limit + 1).read_to_end(&mut bytes).map_err(|e| format!("cannot be read: {e}"))?;
    if bytes.len() as u64 > limit {
        return Err(format!("it holds more than {what} ({limit} bytes)"));
    }
    Ok(bytes)
}

/// A file `reference` written in a file in folder `base`, read whole (at most
/// [`MAX_REFERENCED`] bytes), with the folder rule.
pub fn read_referenced(base: &Path, reference: &str) -> Result<(PathBuf, Vec<u8>), String> {
    let path = resolve(base, reference)?;
    let bytes = read_limited(&path, MAX_REFERENCED, true, "the limit for a referenced file")
        .map_err(|m| format!("'{reference}': {m}"))?;
    Ok((path, bytes))
}

/// A file the user named (not confined): a regular file, read whole.
pub fn read_named(path: &Path) -> Result<Vec<u8>, String> {
    let mut file = open_regular(path, false).map_err(|m| format!("cannot read: {m}"))?;
    let mut bytes = Vec::new();
    file.read_to_end(&mut bytes).map_err(|e| format!("cannot read: {e}"))?;
    Ok(bytes)
}

/// Decodes the percent escapes of a URI reference (`%20` is a space); `None` for a
/// malformed escape or a result that is not UTF-8.
pub fn percent_decode(uri: &str) -> Option<String> {
    let bytes = uri.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = std::str::from_utf8(bytes.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

/// Whether a URI reference has a scheme (`file:`, `http:`...): letters, digits, `+ - .`
/// after a first letter, then `:` (more than one character, so `C:` is not one).
pub fn has_scheme(uri: &str) -> bool {
    match uri.split_once(':') {
        Some((scheme, _)) => {
            scheme.len() > 1
                && scheme.starts_with(|c: char| c.is_ascii_alphabetic())
                && scheme.chars().all(|c| c.is_ascii_alphanumeric() || matches!(c, '+' | '-' | '.'))
        }
        None => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percent_escapes_and_schemes() {
        assert_eq!(percent_decode("a%20b%2Fc.bin").as_deref(), Some("a b/c.bin"));
        assert_eq!(percent_decode("bad%2"), None);
        assert_eq!(percent_decode("bad%zz"), None);
        assert!(has_scheme("file:///etc/passwd") && has_scheme("http://x/y.bin"));
        assert!(!has_scheme("buffer.bin") && !has_scheme("a/b:c.bin") && !has_scheme("C:x.bin"));
    }

    #[test]
    fn references_stay_in_their_folder() {
        let root = std::env::temp_dir().join(format!("illume-confine-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        let inner = root.join("inner");
        std::fs::create_dir_all(inner.join("sub")).unwrap();
        std::fs::write(inner.join("sub/a.bin"), b"1234").unwrap();
        std::fs::write(root.join("secret.bin"), b"secret").unwrap();
        assert_eq!(
            resolve(&inner, "sub/a.bin").unwrap(),
            std::fs::canonicalize(inner.join("sub/a.bin")).unwrap()
        );
        assert!(resolve(&inner, "sub/../sub/a.bin").is_ok(), "'..' that stays inside is fine");
        let e = resolve(&inner, "../secret.bin").unwrap_err();
        assert!(e.contains("outside"), "{e}");
        let e = resolve(&inner, "/etc/passwd").unwrap_err();
        assert!(e.contains("absolute"), "{e}");
        #[cfg(unix)]
        {
            std::os::unix::fs::symlink("../secret.bin", inner.join("link.bin")).unwrap();
            let e = resolve(&inner, "link.bin").unwrap_err();
            assert!(e.contains("outside") && !e.contains("secret\""), "{e}");
        }
        let e = read_limited(&inner.join("sub/a.bin"), 3, true, "its byteLength").unwrap_err();
        assert!(e.contains("more than its byteLength"), "{e}");
        assert_eq!(read_limited(&inner.join("sub/a.bin"), 4, true, "x").unwrap(), b"1234");
        let e = open_regular(&inner, false).unwrap_err();
        assert!(e.contains("a folder"), "{e}");
        std::fs::remove_dir_all(&root).unwrap();
    }
}
