//! The text of line-based files (OBJ, MTL) whose names may not be UTF-8.
//!
//! Old exporters write material, object and group names in Latin-1 (ISO 8859-1) or a
//! Windows code page. Such a line is read as Latin-1 (every byte one character, so the same
//! name decodes the same way in the OBJ and its MTL and `usemtl` still finds `newmtl`), with
//! one warning for the file. A line with other statements that is not UTF-8 means the file
//! is not text at all (a binary file with a text extension) and stays an error.

use crate::error::InputError;
use std::borrow::Cow;
use std::path::Path;

/// `bytes` as text: UTF-8 as it is; otherwise each line that is not UTF-8 and starts with
/// one of `name_statements` (or is a `#` comment) read as Latin-1, with one warning in
/// `warnings` at the first such line. Any other line that is not UTF-8 is an error at its
/// line (`what` names the format, e.g. "an OBJ file").
pub fn decode<'a>(
    bytes: &'a [u8],
    path: &Path,
    what: &str,
    name_statements: &[&str],
    warnings: &mut Vec<InputError>,
) -> Result<Cow<'a, str>, InputError> {
    if let Ok(text) = std::str::from_utf8(bytes) {
        return Ok(Cow::Borrowed(text));
    }
    let mut out = String::with_capacity(bytes.len() + bytes.len() / 8);
    let mut first = None;
    for (i, line) in bytes.split_inclusive(|&b| b == b'\n').enumerate() {
        match std::str::from_utf8(line) {
            Ok(l) => out.push_str(l),
            Err(_) => {
                let keyword = line.split(|b| b.is_ascii_whitespace()).find(|w| !w.is_empty()).unwrap_or(&[]);
                let named =
                    keyword.first() == Some(&b'#') || name_statements.iter().any(|s| s.as_bytes() == keyword);
                if !named {
                    return Err(InputError::at_line(
                        path,
                        i + 1,
                        format!("this is not text (invalid UTF-8); is it really {what}?"),
                    ));
                }
                first.get_or_insert(i + 1);
                out.extend(line.iter().map(|&b| b as char));
            }
        }
    }
    if let Some(line) = first {
        warnings.push(InputError::at_line(
            path,
            line,
            "a name that is not UTF-8: read as Latin-1 (ISO 8859-1), here and on any later such line",
        ));
    }
    Ok(Cow::Owned(out))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn latin1_names_decode_with_one_warning_and_binary_stays_an_error() {
        let mut w = Vec::new();
        let t = decode(
            b"v 0 0 0\nusemtl caf\xe9\ng gr\xfcn\n",
            Path::new("a.obj"),
            "an OBJ file",
            &["usemtl", "g"],
            &mut w,
        )
        .unwrap();
        assert_eq!(t, "v 0 0 0\nusemtl café\ng grün\n");
        assert_eq!(w.len(), 1);
        assert_eq!(w[0].location, Some(crate::Location::Line(2)));
        let mut w = Vec::new();
        let e = decode(b"v 0 0 0\nf \xff\xfe 2 3\n", Path::new("a.obj"), "an OBJ file", &["usemtl"], &mut w)
            .unwrap_err();
        assert_eq!(e.location, Some(crate::Location::Line(2)));
        assert!(e.message.contains("not text"));
        assert!(matches!(decode(b"ok\n", Path::new("a"), "", &[], &mut w).unwrap(), Cow::Borrowed(_)));
    }
}
