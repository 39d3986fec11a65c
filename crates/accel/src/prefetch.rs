//! Software prefetch: a hint that the cache lines of a node or packet will be read soon.
//!
//! Random rays spend most of their time waiting for memory: each node's children are known only
//! once the node has been read, so the loads of a traversal form a chain. When a node sends
//! children to the stack, asking for their lines right away lets those misses overlap with the
//! work on the nearest child instead of starting when they are popped.

use crate::traverse::Packet;

/// Bytes to prefetch for a child of a node of type `N`: enough for either a node or a packet.
pub(crate) const fn prefetch_len<N>() -> usize {
    let n = size_of::<N>();
    let p = size_of::<Packet>();
    if n > p { n } else { p }
}

/// Asks for the cache lines of the `len` bytes at `p` to be brought into all cache levels. A
/// hint only: it never faults (whatever the address) and changes nothing visible, so results
/// do not depend on it. A no-op on targets other than x86-64 (wasm32 has no prefetch).
#[inline(always)]
pub(crate) fn prefetch_bytes(p: *const u8, len: usize) {
    #[cfg(target_arch = "x86_64")]
    {
        // A line every 64 bytes, and the one holding the last byte (the same line again when
        // `p` is aligned, as nodes and packets are: to 128 and 32 bytes).
        for line in 0..len / 64 {
            prefetch_line(p.wrapping_add(line * 64));
        }
        prefetch_line(p.wrapping_add(len - 1));
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = (p, len);
}

/// `prefetcht0` on the line holding `p`.
#[cfg(target_arch = "x86_64")]
#[allow(unsafe_code)]
#[inline(always)]
fn prefetch_line(p: *const u8) {
    use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
    // SAFETY: `_mm_prefetch` needs SSE, which every x86-64 processor has (it is in the target's
    // baseline features), and it dereferences nothing: a prefetch of any address, mapped or
    // not, neither faults nor changes memory.
    unsafe { _mm_prefetch::<_MM_HINT_T0>(p.cast::<i8>()) }
}
