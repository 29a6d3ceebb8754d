//! Discovery and one-time registration of the TrueType font the figures are drawn with.
//!
//! plotters' `ab_glyph` text backend has no access to the system's font configuration: a
//! font file must be read and registered at run time; the figures' own text drawing (see
//! `text.rs`) uses the same parsed font. The file comes from the environment variable
//! [`FONT_ENV_VAR`] when it is set, otherwise from a list of common locations of DejaVu
//! Sans and Liberation Sans on Debian/Ubuntu, Fedora, Arch and macOS.

use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

use ab_glyph::{FontRef, InvalidFont};
use plotters::style::{FontStyle, register_font};

/// The environment variable that names the `.ttf` file to draw figure text with. When it is
/// set (and not empty) it is the only candidate: a wrong path is reported, not skipped.
pub const FONT_ENV_VAR: &str = "MUSCLEBENCH_FONT";

/// The font family name the figure text is drawn with; the discovered font is registered
/// under it.
pub(crate) const FONT_FAMILY: &str = "sans-serif";

/// Common locations of a sans-serif TrueType font, most likely first.
const DEFAULT_FONT_PATHS: &[&str] = &[
    // Debian, Ubuntu (fonts-dejavu-core, fonts-liberation)
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
    "/usr/share/fonts/truetype/liberation2/LiberationSans-Regular.ttf",
    // Fedora (dejavu-sans-fonts, liberation-sans-fonts), older Fedora and openSUSE
    "/usr/share/fonts/dejavu-sans-fonts/DejaVuSans.ttf",
    "/usr/share/fonts/liberation-sans/LiberationSans-Regular.ttf",
    "/usr/share/fonts/liberation-sans-fonts/LiberationSans-Regular.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/truetype/DejaVuSans.ttf",
    // Arch (ttf-dejavu, ttf-liberation)
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/share/fonts/liberation/LiberationSans-Regular.ttf",
    // macOS (fonts installed for all users, Homebrew, the system's Arial)
    "/Library/Fonts/DejaVuSans.ttf",
    "/opt/homebrew/share/fonts/DejaVuSans.ttf",
    "/System/Library/Fonts/Supplemental/Arial.ttf",
];

/// Why no font could be registered for the figures.
#[derive(Debug, Clone, thiserror::Error)]
pub enum FontError {
    /// None of the candidate paths is an existing file.
    #[error(
        "no font file found for the figures; tried: {}. Install a font \
         (Debian/Ubuntu: `apt-get install fonts-dejavu-core`; Fedora: `dnf install \
         dejavu-sans-fonts`) or set {FONT_ENV_VAR} to the path of a .ttf file",
        display_paths(tried)
    )]
    NotFound {
        /// The paths that were looked at, in order.
        tried: Vec<PathBuf>,
    },
    /// The font file exists but cannot be read.
    #[error("cannot read font file {}: {source}", path.display())]
    Unreadable {
        /// The font file.
        path: PathBuf,
        /// The I/O error (shared: the outcome of the one registration is handed to every
        /// caller, see [`ensure_font`]).
        #[source]
        source: Arc<std::io::Error>,
    },
    /// The file was read but is not a TrueType/OpenType font.
    #[error(
        "{} is not a usable TrueType/OpenType font; set {FONT_ENV_VAR} to a .ttf file",
        path.display()
    )]
    Invalid {
        /// The font file.
        path: PathBuf,
        /// The parser's error.
        #[source]
        source: InvalidFont,
    },
}

/// The paths joined for an error message.
fn display_paths(paths: &[PathBuf]) -> String {
    let shown: Vec<String> = paths.iter().map(|p| p.display().to_string()).collect();
    shown.join(", ")
}

/// The font files to try, in order: the path in [`FONT_ENV_VAR`] alone when that variable
/// is set and not empty, otherwise the common system locations (and `~/Library/Fonts` on
/// macOS).
pub fn font_candidates() -> Vec<PathBuf> {
    if let Some(path) = std::env::var_os(FONT_ENV_VAR).filter(|p| !p.is_empty()) {
        return vec![PathBuf::from(path)];
    }
    let mut candidates: Vec<PathBuf> = DEFAULT_FONT_PATHS.iter().map(PathBuf::from).collect();
    if cfg!(target_os = "macos")
        && let Some(home) = std::env::var_os("HOME")
    {
        candidates.push(Path::new(&home).join("Library/Fonts/DejaVuSans.ttf"));
    }
    candidates
}

/// The first of `candidates` that is an existing file.
///
/// # Errors
/// [`FontError::NotFound`], listing every candidate, when none exists.
pub fn find_font(candidates: &[PathBuf]) -> Result<PathBuf, FontError> {
    candidates
        .iter()
        .find(|path| path.is_file())
        .cloned()
        .ok_or_else(|| FontError::NotFound {
            tried: candidates.to_vec(),
        })
}

/// A font file read, leaked and registered with plotters.
struct RegisteredFont {
    /// Where it was read from.
    path: PathBuf,
    /// The parsed font.
    font: FontRef<'static>,
}

/// Finds the font (see [`font_candidates`]) and registers it with plotters, once per
/// process; returns the path of the registered font.
///
/// The outcome of the first call, success or error, is kept for the life of the process, so
/// the font file is read and leaked (plotters needs `'static` font data) at most once.
///
/// # Errors
/// The [`FontError`] of the first call.
pub fn ensure_font() -> Result<&'static Path, FontError> {
    registered().map(|registered| registered.path.as_path())
}

/// The registered font (see [`ensure_font`]).
pub(crate) fn figure_font() -> Result<&'static FontRef<'static>, FontError> {
    registered().map(|registered| &registered.font)
}

/// The outcome of the one registration of the process.
fn registered() -> Result<&'static RegisteredFont, FontError> {
    static REGISTERED: OnceLock<Result<RegisteredFont, FontError>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            let path = find_font(&font_candidates())?;
            let font = register(&path)?;
            Ok(RegisteredFont { path, font })
        })
        .as_ref()
        .map_err(Clone::clone)
}

/// Reads and parses the font at `path` and registers it with plotters as [`FONT_FAMILY`].
fn register(path: &Path) -> Result<FontRef<'static>, FontError> {
    let bytes = std::fs::read(path).map_err(|source| FontError::Unreadable {
        path: path.to_path_buf(),
        source: Arc::new(source),
    })?;
    let invalid = |source| FontError::Invalid {
        path: path.to_path_buf(),
        source,
    };
    let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
    let font = FontRef::try_from_slice(bytes).map_err(invalid)?;
    // plotters parses the same bytes with the same ab_glyph and fails exactly when that
    // parse fails, dropping ab_glyph's `InvalidFont` for an opaque error of its own; it is
    // restored here (unreachable once the parse above succeeded).
    register_font(FONT_FAMILY, FontStyle::Normal, bytes).map_err(|_| invalid(InvalidFont))?;
    Ok(font)
}

#[cfg(test)]
mod tests {
    use std::error::Error as _;

    use super::*;

    #[test]
    fn unreadable_and_invalid_font_files_keep_their_cause() {
        let dir = tempfile::tempdir().unwrap();
        let error = register(dir.path()).unwrap_err();
        assert!(
            matches!(&error, FontError::Unreadable { path, .. } if path == dir.path()),
            "{error:?}"
        );
        assert!(
            error
                .source()
                .is_some_and(|s| s.is::<Arc<std::io::Error>>())
        );
        let not_a_font = dir.path().join("font.ttf");
        std::fs::write(&not_a_font, b"not a font").unwrap();
        let error = register(&not_a_font).unwrap_err();
        assert!(
            matches!(&error, FontError::Invalid { path, source: InvalidFont } if *path == not_a_font),
            "{error:?}"
        );
    }
}
