//! Reading input files safely: only regular files, and only up to a stated size.
//!
//! A model, scenario or URDF file is refused before it is opened when it is not a
//! regular file (a directory, a FIFO that would block forever, a device such as
//! `/dev/zero` that never ends), and while it is read when it grows beyond
//! [`MAX_INPUT_BYTES`]. The limits are listed in docs/format.md.

use crate::error::{Error, Result};
use std::io::Read;
use std::path::Path;

/// The largest input file read, in bytes (16 MiB; the largest shipped model is a
/// few kB, a 1000-body chain about 200 kB).
pub const MAX_INPUT_BYTES: u64 = 16 * 1024 * 1024;

fn io_error(path: &Path, message: String) -> Error {
    Error::Io {
        path: path.to_path_buf(),
        source: std::io::Error::new(std::io::ErrorKind::InvalidInput, message),
    }
}

/// Read the UTF-8 text of the `what` file (e.g. "model") at `path`, refusing
/// anything that is not a regular file or is larger than [`MAX_INPUT_BYTES`].
pub fn read_input(path: &Path, what: &str) -> Result<String> {
    let io = |source| Error::Io {
        path: path.to_path_buf(),
        source,
    };
    let meta = std::fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        let kind = if meta.is_dir() {
            "a directory"
        } else {
            "not a regular file (a device, FIFO or socket)"
        };
        return Err(io_error(
            path,
            format!("is {kind}: give the path of a {what} file"),
        ));
    }
    let too_large = |size: u64| {
        io_error(
            path,
            format!(
                "the {what} file is larger than the limit of {} MiB ({size} bytes or more): split it or check that it is the right file",
                MAX_INPUT_BYTES / (1024 * 1024)
            ),
        )
    };
    if meta.len() > MAX_INPUT_BYTES {
        return Err(too_large(meta.len()));
    }
    let file = std::fs::File::open(path).map_err(io)?;
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(too_large(bytes.len() as u64));
    }
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        io_error(
            path,
            format!(
                "the {what} file is not UTF-8 text (invalid byte at offset {at}): save it as UTF-8"
            ),
        )
    })
}
