//! The callbacks a host hands to `fmi2Instantiate` (FMI 2.0 standard §2.1.5,
//! `fmi2CallbackFunctions`), and the per-instance log buffers they write into.
//!
//! - `allocateMemory`/`freeMemory` are the C library's `calloc`/`free`.
//! - `stepFinished` is NULL (steps are synchronous; `canRunAsynchronuously` is not used).
//! - `componentEnvironment` is the address of the instance's log buffer. The logger does not
//!   dereference whatever pointer the FMU hands back: it looks the address up among the
//!   live instances' buffers (so an FMU that passes a wrong pointer cannot make the host read
//!   freed or foreign memory); a message whose pointer matches no live buffer goes to the
//!   buffer of the instance with the same name, or else to standard error.
//! - `logger`: in C, `fmi2CallbackLogger` is variadic (`message` is a printf format followed
//!   by its arguments). Defining a variadic function needs the unstable `c_variadic` feature,
//!   so the logger is a non-variadic `extern "C"` function of the five fixed parameters plus
//!   one integer-class sixth parameter. On x86-64 (System V) and AArch64 Linux (AAPCS64), a
//!   variadic call passes its leading integer-class arguments, fixed and variadic alike, in
//!   the same registers as a non-variadic call, so the fixed parameters arrive intact and the
//!   sixth parameter holds the first variadic argument if that is a pointer or an integer;
//!   extra arguments are simply not read. The sixth parameter is read only when `message`
//!   contains exactly one conversion among `%s %d %i %u %x %X %c %p` (with an optional
//!   `hh h l ll z j t` length and no flags, width or precision), i.e. when the FMU promised
//!   exactly one such argument. Any other format (floating-point conversions, which travel
//!   in vector registers; several conversions; widths) is logged verbatim, unexpanded. On
//!   other platforms every message is logged verbatim. Our own FMU (`corrugation-fmu`) always
//!   logs with the format `"%s"` and one string argument, which is expanded.

use std::ffi::{c_char, c_int, c_void, CStr};
use std::sync::{Arc, Mutex, MutexGuard};

use super::error::{LogRecord, Status};
use super::library::{c_text, CallbackFunctions, Fmi2ComponentEnvironment, Fmi2String};

extern "C" {
    fn calloc(nobj: usize, size: usize) -> *mut c_void;
    fn free(ptr: *mut c_void);
}

/// The per-instance log buffer the logger writes into.
#[derive(Debug)]
pub(super) struct LogSink {
    pub(super) instance_name: String,
    records: Mutex<Vec<LogRecord>>,
}

impl LogSink {
    /// The address handed to the FMU as `componentEnvironment`.
    fn address(&self) -> usize {
        self as *const LogSink as usize
    }

    pub(super) fn lock(&self) -> MutexGuard<'_, Vec<LogRecord>> {
        self.records.lock().unwrap_or_else(|p| p.into_inner())
    }
}

/// The live instances' log buffers, by their address (the `componentEnvironment`).
static SINKS: Mutex<Vec<(usize, Arc<LogSink>)>> = Mutex::new(Vec::new());

fn sinks() -> MutexGuard<'static, Vec<(usize, Arc<LogSink>)>> {
    SINKS.lock().unwrap_or_else(|p| p.into_inner())
}

/// Whether this platform passes the first integer-class variadic argument where a
/// non-variadic sixth integer parameter is read (see the module documentation).
const READ_FIRST_VARARG: bool = cfg!(any(
    all(target_arch = "x86_64", not(target_os = "windows")),
    all(target_arch = "aarch64", target_os = "linux")
));

/// One printf conversion that the logger can expand from the sixth argument.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Conversion {
    Str,
    Signed(u8),
    Unsigned(u8, char),
    Char,
    Pointer,
}

/// Splits a printf format: the literal pieces and at most one expandable conversion.
/// `None` when the format has anything else (several conversions, flags, width, floats).
fn plan(format: &str) -> Option<(String, Option<(Conversion, String)>)> {
    let mut before = String::new();
    let mut after = String::new();
    let mut conversion = None;
    let mut chars = format.chars().peekable();
    while let Some(c) = chars.next() {
        let out = if conversion.is_some() {
            &mut after
        } else {
            &mut before
        };
        if c != '%' {
            out.push(c);
            continue;
        }
        if chars.peek() == Some(&'%') {
            chars.next();
            out.push('%');
            continue;
        }
        if conversion.is_some() {
            return None;
        }
        let mut length = String::new();
        while let Some(&m) = chars.peek() {
            if "hlzjt".contains(m) && length.len() < 2 {
                length.push(m);
                chars.next();
            } else {
                break;
            }
        }
        // Integer width in bytes from the length modifier ("" and "h"/"hh": promoted int).
        let bytes = match length.as_str() {
            "" => 4,
            "hh" => 1,
            "h" => 2,
            "l" | "ll" | "z" | "j" | "t" => 8,
            _ => return None,
        };
        conversion = Some(match chars.next()? {
            's' if length.is_empty() => Conversion::Str,
            'd' | 'i' => Conversion::Signed(bytes),
            k @ ('u' | 'x' | 'X') => Conversion::Unsigned(bytes, k),
            'c' if length.is_empty() => Conversion::Char,
            'p' if length.is_empty() => Conversion::Pointer,
            _ => return None,
        });
    }
    Some((before, conversion.map(|c| (c, after))))
}

/// Expands `format` with `first` as its single argument where [`plan`] allows.
///
/// # Safety
/// If `format` has one `%s` conversion, `first` must be NULL or a NUL-terminated string, as
/// the FMU's printf contract promises.
unsafe fn expand(format: &str, first: usize) -> String {
    let Some((before, conversion)) = plan(format) else {
        return format.to_string();
    };
    let Some((conversion, after)) = conversion else {
        return before;
    };
    if !READ_FIRST_VARARG {
        return format.to_string();
    }
    let value = match conversion {
        Conversion::Str if first == 0 => "(null)".to_string(),
        Conversion::Str => unsafe { CStr::from_ptr(first as *const c_char) }
            .to_string_lossy()
            .into_owned(),
        Conversion::Signed(1) => (first as u8 as i8).to_string(),
        Conversion::Signed(2) => (first as u16 as i16).to_string(),
        Conversion::Signed(4) => (first as u32 as i32).to_string(),
        Conversion::Signed(_) => (first as u64 as i64).to_string(),
        Conversion::Unsigned(bytes, kind) => {
            let v = match bytes {
                1 => first as u8 as u64,
                2 => first as u16 as u64,
                4 => first as u32 as u64,
                _ => first as u64,
            };
            match kind {
                'x' => format!("{v:x}"),
                'X' => format!("{v:X}"),
                _ => v.to_string(),
            }
        }
        Conversion::Char => char::from(first as u8).to_string(),
        Conversion::Pointer => format!("{first:#x}"),
    };
    format!("{before}{value}{after}")
}

/// The logger handed to the FMU (see the module documentation for its signature).
unsafe extern "C" fn logger(
    environment: Fmi2ComponentEnvironment,
    instance_name: Fmi2String,
    status: c_int,
    category: Fmi2String,
    message: Fmi2String,
    first_vararg: usize,
) {
    let _ = std::panic::catch_unwind(|| {
        let instance_name = unsafe { c_text(instance_name) };
        let format = unsafe { c_text(message) };
        let record = LogRecord {
            status: Status::from_raw(status),
            category: unsafe { c_text(category) },
            message: unsafe { expand(&format, first_vararg) },
            instance_name,
        };
        let sink = {
            let sinks = sinks();
            sinks
                .iter()
                .find(|(address, _)| *address == environment as usize)
                .or_else(|| {
                    sinks
                        .iter()
                        .find(|(_, s)| s.instance_name == record.instance_name)
                })
                .map(|(_, sink)| Arc::clone(sink))
        };
        match sink {
            Some(sink) => sink.lock().push(record),
            None => eprintln!("FMU {}: {record}", record.instance_name),
        }
    });
}

/// Creates and registers the log buffer of a new instance called `name`.
pub(super) fn register(name: &str) -> Arc<LogSink> {
    let sink = Arc::new(LogSink {
        instance_name: name.to_string(),
        records: Mutex::new(Vec::new()),
    });
    sinks().push((sink.address(), Arc::clone(&sink)));
    sink
}

/// The callback struct for an instance whose log buffer is `sink`.
pub(super) fn callbacks(sink: &LogSink) -> Box<CallbackFunctions> {
    Box::new(CallbackFunctions {
        logger: Some(logger),
        allocate_memory: Some(calloc),
        free_memory: Some(free),
        step_finished: None,
        component_environment: sink.address() as *mut c_void,
    })
}

/// Removes a buffer from the registry (its instance is gone).
pub(super) fn unregister(sink: &LogSink) {
    let address = sink.address();
    sinks().retain(|(a, _)| *a != address);
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ffi::CString;

    #[test]
    fn format_plans() {
        assert_eq!(plan("plain 100%%"), Some(("plain 100%".into(), None)));
        assert_eq!(
            plan("%s"),
            Some((String::new(), Some((Conversion::Str, String::new()))))
        );
        assert_eq!(
            plan("vr %u bad"),
            Some((
                "vr ".into(),
                Some((Conversion::Unsigned(4, 'u'), " bad".into()))
            ))
        );
        assert_eq!(
            plan("%ld"),
            Some((String::new(), Some((Conversion::Signed(8), String::new()))))
        );
        assert_eq!(plan("T = %g"), None);
        assert_eq!(plan("%s and %s"), None);
        assert_eq!(plan("%5d"), None);
        assert_eq!(plan("trailing %"), None);
    }

    #[test]
    fn expansion() {
        let text = CString::new("hello").unwrap();
        unsafe {
            assert_eq!(expand("%s", text.as_ptr() as usize), "hello");
            assert_eq!(expand("%s", 0), "(null)");
            assert_eq!(expand("T = %g", 12345), "T = %g");
            assert_eq!(expand("n = %d!", (-3i32) as u32 as usize), "n = -3!");
            assert_eq!(expand("x%x", 255), "xff");
            assert_eq!(expand("100%%", 7), "100%");
        }
    }
}
