//! The lab's WebAssembly ABI: the functions web/illum_lab.js calls, over numbers, handles and
//! byte buffers in the module's memory. The one module of illum-lab allowed `unsafe`, for
//! `#[unsafe(no_mangle)]` (exporting a function under its own name) and the `unsafe extern`
//! block that imports the host's clock; it dereferences no pointer.
//!
//! Design. wasm-bindgen would generate this layer, but the JavaScript half of its glue comes from
//! wasm-bindgen-cli at exactly the crate's version: a 45-minute build from source on a fresh
//! machine, whose `--locked` install fails there (docs/lab.md). The page needs little: two
//! classes, [`WebLab`] and [`WebJob`], whose methods take and return numbers, strings, bytes
//! and f32 arrays, or fail with a message. So the module exports plain functions, and the
//! JavaScript half is one small hand-written module (web/illum_lab.js) that gives the page the
//! same classes and methods wasm-bindgen gave it:
//!
//! - **Handles.** `illum_lab_new` and `illum_job_new` return a handle (a number from 1) into a
//!   table of objects that Rust owns; `illum_lab_free` and `illum_job_free` drop one. An unknown
//!   or freed handle is an error, never undefined behaviour.
//! - **Buffers.** Strings (UTF-8), bytes and f32 arrays (little-endian) cross in byte buffers
//!   that Rust owns, in a table of their own. `illum_buf_new(len)` makes one of `len` zero bytes,
//!   and JavaScript writes into it at `illum_buf_ptr(id)`. A function that takes a buffer takes
//!   it over (it leaves the table, whether the call succeeds or not). A function that returns
//!   bytes returns a new buffer's id, which JavaScript copies (`illum_buf_len(id)` bytes from
//!   `illum_buf_ptr(id)`) and frees. Rust never reads through a pointer it is given: JavaScript
//!   writes into a `Vec` that Rust allocated and still owns, between calls, while no Rust
//!   reference to it is alive.
//! - **Results.** Every function returns an `f64` (JavaScript's number): the value (a count, a
//!   size, an id, a pointer, 1 or 0 for a boolean, 0 for nothing), or -1 when the call failed.
//!   Then `illum_error()` returns a buffer with the message ([`LabError`]'s text: the loader's
//!   names file and line), which the glue throws as an `Error`.
//! - **Panics.** A panic aborts the module (wasm32's panic strategy: a trap, which JavaScript
//!   sees as "unreachable"). The panic hook keeps the message first; `illum_panic()` returns it,
//!   so the page can show what went wrong.
//! - **Time.** The module imports one function, `illum.now_ms` (the page's `performance.now()`),
//!   and gives it to `illum_core::clock`, which the radiosity steps' time budget reads.
//!
//! Natively the same functions are ordinary Rust functions without exported names, which is
//! how the tests below call them.

#![allow(unsafe_code)]

use std::cell::RefCell;

use crate::LabError;
use crate::web::{WebJob, WebLab};

/// Objects by handle: handle `h` is slot `h - 1`; freed slots are reused.
struct Slots<T> {
    items: Vec<Option<T>>,
}

impl<T> Slots<T> {
    const fn new() -> Slots<T> {
        Slots { items: Vec::new() }
    }

    fn insert(&mut self, item: T) -> u32 {
        let slot = match self.items.iter().position(Option::is_none) {
            Some(i) => {
                self.items[i] = Some(item);
                i
            }
            None => {
                self.items.push(Some(item));
                self.items.len() - 1
            }
        };
        slot as u32 + 1
    }

    fn get(&mut self, handle: u32) -> Option<&mut T> {
        self.items.get_mut(handle.checked_sub(1)? as usize)?.as_mut()
    }

    fn take(&mut self, handle: u32) -> Option<T> {
        self.items.get_mut(handle.checked_sub(1)? as usize)?.take()
    }
}

thread_local! {
    static LABS: RefCell<Slots<WebLab>> = const { RefCell::new(Slots::new()) };
    static JOBS: RefCell<Slots<WebJob>> = const { RefCell::new(Slots::new()) };
    static BUFFERS: RefCell<Slots<Vec<u8>>> = const { RefCell::new(Slots::new()) };
    static ERROR: RefCell<String> = const { RefCell::new(String::new()) };
    static PANIC: RefCell<String> = const { RefCell::new(String::new()) };
}

/// The largest buffer JavaScript may ask for: a file at the lab's limit.
const MAX_BUFFER: usize = crate::MAX_FILE_BYTES;

// SAFETY: web/illum_lab.js supplies `illum.now_ms` as a function of no arguments returning a
// number, which is this signature; it has no preconditions, hence `safe fn`.
#[cfg(target_arch = "wasm32")]
#[link(wasm_import_module = "illum")]
unsafe extern "C" {
    /// The page's `performance.now()`, in milliseconds.
    safe fn now_ms() -> f64;
}

/// Once per module: the host's clock for illum_core::clock, and the panic hook.
fn start() {
    static STARTED: std::sync::Once = std::sync::Once::new();
    STARTED.call_once(|| {
        #[cfg(target_arch = "wasm32")]
        illum_core::clock::set_host_clock(|| now_ms());
        let default = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            let _ = PANIC.try_with(|p| p.try_borrow_mut().map(|mut p| *p = info.to_string()));
            default(info);
        }));
    });
}

fn invalid(message: String) -> LabError {
    LabError::Invalid(message)
}

/// The value, or -1 with the error kept for `illum_error`.
fn answer(result: Result<f64, LabError>) -> f64 {
    result.unwrap_or_else(|e| {
        ERROR.with_borrow_mut(|m| *m = e.to_string());
        -1.0
    })
}

fn give(bytes: Vec<u8>) -> f64 {
    f64::from(BUFFERS.with_borrow_mut(|b| b.insert(bytes)))
}

fn give_str(s: &str) -> f64 {
    give(s.as_bytes().to_vec())
}

fn give_f32s(v: &[f32]) -> f64 {
    give(v.iter().flat_map(|x| x.to_le_bytes()).collect())
}

fn take(id: u32) -> Result<Vec<u8>, LabError> {
    BUFFERS.with_borrow_mut(|b| b.take(id)).ok_or_else(|| invalid(format!("no buffer {id} (taken or freed already)")))
}

fn take_str(id: u32) -> Result<String, LabError> {
    String::from_utf8(take(id)?).map_err(|e| invalid(format!("a text argument is not UTF-8: {e}")))
}

fn take_f32s(id: u32) -> Result<Vec<f32>, LabError> {
    let bytes = take(id)?;
    if bytes.len() % 4 != 0 {
        return Err(invalid(format!("an array of f32 has a multiple of 4 bytes, not {}", bytes.len())));
    }
    Ok(bytes.chunks_exact(4).map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect())
}

fn with_lab(handle: u32, f: impl FnOnce(&mut WebLab) -> Result<f64, LabError>) -> f64 {
    answer(LABS.with_borrow_mut(|t| {
        t.get(handle).ok_or_else(|| invalid(format!("no lab with handle {handle} (freed already?)"))).and_then(f)
    }))
}

fn with_job(handle: u32, f: impl FnOnce(&mut WebJob) -> Result<f64, LabError>) -> f64 {
    answer(JOBS.with_borrow_mut(|t| {
        t.get(handle).ok_or_else(|| invalid(format!("no job with handle {handle} (freed already?)"))).and_then(f)
    }))
}

fn ok(_: ()) -> f64 {
    0.0
}

fn flag(b: bool) -> f64 {
    if b { 1.0 } else { 0.0 }
}

fn address(bytes: &[u8]) -> f64 {
    bytes.as_ptr() as usize as f64
}

// ---- buffers and messages ------------------------------------------------------------------

/// A new buffer of `len` zero bytes, for JavaScript to fill; its id.
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_buf_new(len: usize) -> f64 {
    start();
    answer(if len > MAX_BUFFER {
        Err(invalid(format!("{len} bytes are over the lab's limit of {MAX_BUFFER} bytes (64 MiB) per file")))
    } else {
        Ok(give(vec![0; len]))
    })
}

/// Where buffer `id`'s bytes start in the module's memory.
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_buf_ptr(id: u32) -> f64 {
    answer(BUFFERS.with_borrow_mut(|b| b.get(id).map(|v| address(v))).ok_or_else(|| invalid(format!("no buffer {id}"))))
}

/// Buffer `id`'s length in bytes.
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_buf_len(id: u32) -> f64 {
    answer(
        BUFFERS
            .with_borrow_mut(|b| b.get(id).map(|v| v.len() as f64))
            .ok_or_else(|| invalid(format!("no buffer {id}"))),
    )
}

/// Frees buffer `id`.
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_buf_free(id: u32) -> f64 {
    answer(take(id).map(|_| 0.0))
}

/// The message of the last call that returned -1, as a buffer.
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_error() -> f64 {
    give(ERROR.with_borrow(|m| m.as_bytes().to_vec()))
}

/// The message of the panic that stopped the module (empty if none), as a buffer.
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_panic() -> f64 {
    give(PANIC.with_borrow(|m| m.as_bytes().to_vec()))
}

// ---- WebLab --------------------------------------------------------------------------------

/// A new lab on the lecture sphere; its handle.
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_new() -> f64 {
    start();
    f64::from(LABS.with_borrow_mut(|t| t.insert(WebLab::new())))
}

/// Drops lab `h`.
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_free(h: u32) -> f64 {
    answer(LABS.with_borrow_mut(|t| t.take(h)).map(|_| 0.0).ok_or_else(|| invalid(format!("no lab with handle {h}"))))
}

/// [`WebLab::stage`]: the name and bytes buffers.
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_stage(h: u32, name: u32, bytes: u32) -> f64 {
    let args = take_str(name).and_then(|n| Ok((n, take(bytes)?)));
    with_lab(h, |l| {
        let (name, bytes) = args?;
        l.stage(&name, bytes).map(ok)
    })
}

/// [`WebLab::unstage`].
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_unstage(h: u32) -> f64 {
    with_lab(h, |l| {
        l.unstage();
        Ok(0.0)
    })
}

/// [`WebLab::load`]: the warnings' buffer.
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_load(h: u32, main: u32) -> f64 {
    let main = take_str(main);
    with_lab(h, |l| l.load(&main?).map(|w| give_str(&w)))
}

/// [`WebLab::name`].
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_name(h: u32) -> f64 {
    with_lab(h, |l| Ok(give_str(&l.name())))
}

/// [`WebLab::n_triangles`].
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_n_triangles(h: u32) -> f64 {
    with_lab(h, |l| Ok(f64::from(l.n_triangles())))
}

/// [`WebLab::set_mode`].
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_set_mode(h: u32, name: u32) -> f64 {
    let name = take_str(name);
    with_lab(h, |l| l.set_mode(&name?).map(ok))
}

/// [`WebLab::set_split`].
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_set_split(h: u32, right: u32, divider: u32) -> f64 {
    let right = take_str(right);
    with_lab(h, |l| l.set_split(&right?, divider).map(ok))
}

/// [`WebLab::set_model`].
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_set_model(h: u32, name: u32) -> f64 {
    let name = take_str(name);
    with_lab(h, |l| l.set_model(&name?).map(ok))
}

/// [`WebLab::model`].
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_model(h: u32) -> f64 {
    with_lab(h, |l| Ok(give_str(&l.model())))
}

/// [`WebLab::global_ambient`]: an f32 array.
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_global_ambient(h: u32) -> f64 {
    with_lab(h, |l| Ok(give_f32s(&l.global_ambient())))
}

/// [`WebLab::set_global_ambient`].
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_set_global_ambient(h: u32, r: f32, g: f32, b: f32) -> f64 {
    with_lab(h, |l| l.set_global_ambient(r, g, b).map(ok))
}

/// [`WebLab::n_lights`].
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_n_lights(h: u32) -> f64 {
    with_lab(h, |l| Ok(f64::from(l.n_lights())))
}

/// [`WebLab::light`]: an f32 array.
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_light(h: u32, idx: u32) -> f64 {
    with_lab(h, |l| Ok(give_f32s(&l.light(idx))))
}

/// [`WebLab::set_light`]: the numbers as an f32 array.
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_set_light(h: u32, idx: u32, numbers: u32) -> f64 {
    let numbers = take_f32s(numbers);
    with_lab(h, |l| l.set_light(idx, &numbers?).map(ok))
}

/// [`WebLab::remove_light`].
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_remove_light(h: u32, idx: u32) -> f64 {
    with_lab(h, |l| l.remove_light(idx).map(ok))
}

/// [`WebLab::material_names`].
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_material_names(h: u32) -> f64 {
    with_lab(h, |l| Ok(give_str(&l.material_names())))
}

/// [`WebLab::material`]: an f32 array.
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_material(h: u32, idx: u32) -> f64 {
    with_lab(h, |l| Ok(give_f32s(&l.material(idx))))
}

/// [`WebLab::set_material`]: the numbers as an f32 array.
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_set_material(h: u32, idx: u32, numbers: u32) -> f64 {
    let numbers = take_f32s(numbers);
    with_lab(h, |l| l.set_material(idx, &numbers?).map(ok))
}

/// [`WebLab::set_level`].
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_set_level(h: u32, level: u32) -> f64 {
    with_lab(h, |l| l.set_level(level).map(ok))
}

/// [`WebLab::set_size`].
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_set_size(h: u32, width: u32, height: u32) -> f64 {
    with_lab(h, |l| l.set_size(width, height).map(ok))
}

/// [`WebLab::orbit`].
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_orbit(h: u32, yaw: f32, pitch: f32, zoom: f32) -> f64 {
    with_lab(h, |l| {
        l.orbit(yaw, pitch, zoom);
        Ok(0.0)
    })
}

/// [`WebLab::reset_view`].
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_reset_view(h: u32) -> f64 {
    with_lab(h, |l| {
        l.reset_view();
        Ok(0.0)
    })
}

/// [`WebLab::render`].
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_render(h: u32) -> f64 {
    with_lab(h, |l| {
        l.render();
        Ok(0.0)
    })
}

/// [`WebLab::width`].
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_width(h: u32) -> f64 {
    with_lab(h, |l| Ok(f64::from(l.width())))
}

/// [`WebLab::height`].
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_height(h: u32) -> f64 {
    with_lab(h, |l| Ok(f64::from(l.height())))
}

/// Where the frame's RGBA bytes ([`WebLab::rgba`]) start in the module's memory: the page views
/// them in place (valid until the next call into the module) instead of copying.
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_rgba_ptr(h: u32) -> f64 {
    with_lab(h, |l| Ok(address(l.rgba())))
}

/// The frame's length in bytes.
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_rgba_len(h: u32) -> f64 {
    with_lab(h, |l| Ok(l.rgba().len() as f64))
}

/// [`WebLab::readout`]: JSON, or an empty string.
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_readout(h: u32, x: u32, y: u32) -> f64 {
    with_lab(h, |l| Ok(give_str(&l.readout(x, y))))
}

/// [`WebLab::export_scene`].
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_export_scene(h: u32) -> f64 {
    with_lab(h, |l| Ok(give_str(&l.export_scene())))
}

/// [`WebLab::edited_mtl_materials`].
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_edited_mtl_materials(h: u32) -> f64 {
    with_lab(h, |l| Ok(give_str(&l.edited_mtl_materials())))
}

/// [`WebLab::export_name`].
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_export_name(h: u32) -> f64 {
    with_lab(h, |l| Ok(give_str(&l.export_name())))
}

/// [`WebLab::export_path`].
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_export_path(h: u32) -> f64 {
    with_lab(h, |l| Ok(give_str(&l.export_path())))
}

/// [`WebLab::source_names`].
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_source_names(h: u32) -> f64 {
    with_lab(h, |l| Ok(give_str(&l.source_names())))
}

/// [`WebLab::source_file`]: the bytes.
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_lab_source_file(h: u32, name: u32) -> f64 {
    let name = take_str(name);
    with_lab(h, |l| Ok(give(l.source_file(&name?))))
}

// ---- WebJob --------------------------------------------------------------------------------

/// A new job for the worker; its handle.
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_job_new() -> f64 {
    start();
    f64::from(JOBS.with_borrow_mut(|t| t.insert(WebJob::new())))
}

/// Drops job `h`.
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_job_free(h: u32) -> f64 {
    answer(JOBS.with_borrow_mut(|t| t.take(h)).map(|_| 0.0).ok_or_else(|| invalid(format!("no job with handle {h}"))))
}

/// [`WebJob::stage`]: the name and bytes buffers.
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_job_stage(h: u32, name: u32, bytes: u32) -> f64 {
    let args = take_str(name).and_then(|n| Ok((n, take(bytes)?)));
    with_job(h, |j| {
        let (name, bytes) = args?;
        j.stage(&name, bytes).map(ok)
    })
}

/// [`WebJob::start`].
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_job_start(h: u32, main: u32, method: u32, spp: u32) -> f64 {
    let args = take_str(main).and_then(|m| Ok((m, take_str(method)?)));
    with_job(h, |j| {
        let (main, method) = args?;
        j.start(&main, &method, spp).map(ok)
    })
}

/// [`WebJob::step`]: 1 when the image is final, else 0.
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_job_step(h: u32) -> f64 {
    with_job(h, |j| j.step().map(flag))
}

/// Where the image's RGBA bytes ([`WebJob::rgba`]) start in the module's memory.
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_job_rgba_ptr(h: u32) -> f64 {
    with_job(h, |j| Ok(address(j.rgba())))
}

/// The image's length in bytes.
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_job_rgba_len(h: u32) -> f64 {
    with_job(h, |j| Ok(j.rgba().len() as f64))
}

/// [`WebJob::width`].
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_job_width(h: u32) -> f64 {
    with_job(h, |j| Ok(f64::from(j.width())))
}

/// [`WebJob::height`].
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_job_height(h: u32) -> f64 {
    with_job(h, |j| Ok(f64::from(j.height())))
}

/// [`WebJob::samples`].
#[cfg_attr(target_arch = "wasm32", unsafe(no_mangle))]
pub extern "C" fn illum_job_samples(h: u32) -> f64 {
    with_job(h, |j| Ok(f64::from(j.samples())))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn put(bytes: &[u8]) -> u32 {
        let id = illum_buf_new(bytes.len());
        BUFFERS.with_borrow_mut(|b| b.get(id as u32).unwrap().copy_from_slice(bytes));
        id as u32
    }

    fn got(id: f64) -> Vec<u8> {
        assert!(id >= 1.0, "not a buffer id: {id}");
        take(id as u32).unwrap()
    }

    fn error() -> String {
        String::from_utf8(got(illum_error())).unwrap()
    }

    #[test]
    fn strings_bytes_and_numbers_cross_as_buffers_and_errors_carry_the_message() {
        let lab = illum_lab_new() as u32;
        assert_eq!(String::from_utf8(got(illum_lab_name(lab))).unwrap(), "scenes/01_lecture_sphere.toml");
        assert_eq!(illum_lab_n_triangles(lab), 1024.0);
        let light = got(illum_lab_light(lab, 0));
        assert_eq!(light.len(), 4 * crate::web::LIGHT_FIELDS);
        assert_eq!(illum_lab_set_light(lab, 1, put(&light)), 0.0);
        assert_eq!(illum_lab_n_lights(lab), 2.0);
        // A bad value: -1, and the message names it.
        assert_eq!(illum_lab_set_mode(lab, put(b"glossy")), -1.0);
        assert!(error().starts_with("unknown shading mode `glossy`"));
        // The loader's error names file and line.
        assert_eq!(
            illum_lab_stage(lab, put(b"bad.toml"), put(b"[camera]\neye = [0, 0, 3]\ntarget = [0, 0, 0]\nfov = 400\n")),
            0.0
        );
        assert_eq!(illum_lab_load(lab, put(b"")), -1.0);
        let message = error();
        assert!(message.starts_with("bad.toml:4:") && message.contains("fov"), "{message}");
        // An array of the wrong length, bytes that are not UTF-8, a bad handle, a buffer taken.
        assert_eq!(illum_lab_set_material(lab, 0, put(&[0; 7])), -1.0);
        assert!(error().contains("multiple of 4 bytes"));
        assert_eq!(illum_lab_set_model(lab, put(&[0xff, 0xfe])), -1.0);
        assert!(error().contains("not UTF-8"));
        let arg = put(b"phong");
        assert_eq!(illum_lab_set_mode(lab + 7, arg), -1.0);
        assert!(error().starts_with(&format!("no lab with handle {}", lab + 7)));
        assert_eq!(illum_lab_set_mode(lab, arg), -1.0, "the failed call took the buffer over");
        assert_eq!(illum_buf_new(MAX_BUFFER + 1), -1.0);
        // The frame is viewed in place.
        assert_eq!(illum_lab_render(lab), 0.0);
        assert_eq!(illum_lab_rgba_len(lab), 512.0 * 512.0 * 4.0);
        assert!(illum_lab_rgba_ptr(lab) > 0.0);
        assert_eq!(illum_lab_free(lab), 0.0);
        assert_eq!(illum_lab_free(lab), -1.0);
    }

    #[test]
    fn a_job_runs_to_its_final_image() {
        let job = illum_job_new() as u32;
        assert_eq!(illum_job_step(job), -1.0);
        assert_eq!(error(), "no job started");
        assert_eq!(illum_job_rgba_len(job), 0.0);
        let scene = crate::LECTURE_SPHERE.replace("width = 512", "width = 16").replace("height = 512", "height = 16");
        assert_eq!(illum_job_stage(job, put(b"s.toml"), put(scene.as_bytes())), 0.0);
        assert_eq!(illum_job_start(job, put(b"s.toml"), put(b"whitted"), 1), -1.0);
        assert!(error().starts_with("unknown global method `whitted`"));
        assert_eq!(illum_job_start(job, put(b"s.toml"), put(b"raytrace"), 1), 0.0);
        let mut steps = 0;
        while illum_job_step(job) == 0.0 {
            steps += 1;
            assert!(steps < 100, "16 rows take one step or a few");
        }
        assert_eq!((illum_job_width(job), illum_job_height(job)), (16.0, 16.0));
        assert_eq!(illum_job_rgba_len(job), 16.0 * 16.0 * 4.0);
        assert_eq!(illum_job_free(job), 0.0);
        assert_eq!(illum_job_step(job), -1.0);
    }

    #[test]
    fn freed_slots_are_reused_and_handle_zero_is_never_valid() {
        let mut slots = Slots::new();
        let (a, b) = (slots.insert('a'), slots.insert('b'));
        assert_eq!((a, b), (1, 2));
        assert_eq!(slots.take(a), Some('a'));
        assert_eq!(slots.insert('c'), 1);
        assert_eq!(slots.get(0), None);
        assert_eq!(slots.get(3), None);
        assert_eq!(slots.get(2), Some(&mut 'b'));
    }
}
