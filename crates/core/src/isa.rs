//! Run-time choice of SIMD instructions: [`Isa`], the instruction sets this processor has, and
//! [`multiversion!`](crate::multiversion), the one way illum compiles a function several times,
//! once per instruction set, and calls the copy the processor runs.
//!
//! The target stays baseline x86-64 (a binary runs on every x86-64 machine), so wider
//! instructions come only from copies of code compiled with `#[target_feature]`. Those copies
//! compute the same IEEE operations as the baseline's (Rust neither contracts `a * b + c` into a
//! fused multiply-add nor reorders float operations; an explicit [`f32::mul_add`] is one
//! `vfmadd` with FMA and a correctly rounded library call without), so every copy gives the
//! same bits, and the lane forms are tested bit for bit against their references on each.
//!
//! An [`Isa`] is a proof that the processor has its instructions: it is made only by
//! [`Isa::detect`] and [`Isa::available`], which ask the processor, and inside the copies that
//! [`multiversion!`](crate::multiversion) compiles for it. Code that takes one may therefore use
//! that set's intrinsics (in an `unsafe` block citing the `Isa`); the copies choose by
//! [`Isa::level`], a constant in each copy once inlined, so the choice costs nothing there.
//!
//! ```
//! use illum_core::isa::{Isa, Level};
//!
//! illum_core::multiversion! {
//!     /// The sum of `a[i] * b[i]` (fused multiply-adds, in lane order), compiled for each
//!     /// instruction set; `isa` picks the copy.
//!     #[must_use]
//!     pub fn dot<const N: usize>(isa: Isa, a: &[f32; N], b: &[f32; N]) -> f32 {
//!         // Here `isa` is the copy's own instruction set, a constant.
//!         let _ = isa.level() == Level::Base;
//!         a.iter().zip(b).fold(0.0, |s, (x, y)| x.mul_add(*y, s))
//!     }
//! }
//!
//! let (a, b) = ([1.0, 2.0, 3.0], [4.0, 5.0, 6.0]);
//! for isa in Isa::available() {
//!     assert_eq!(dot(isa, &a, &b), 32.0);
//! }
//! assert_eq!(dot(Isa::detect(), &a, &b), dot(Isa::BASE, &a, &b));
//! ```

use std::fmt;
use std::sync::OnceLock;

/// An instruction set that this processor runs, as a value that only a check of the processor
/// (or a copy of code compiled for that set) makes; see the [module documentation](self).
#[derive(Clone, Copy, PartialEq, Eq)]
pub struct Isa(Level);

/// The instruction sets the lane code is compiled for, widest first.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Level {
    /// AVX-512 F, VL, BW and DQ (which imply AVX2 and FMA).
    #[cfg(target_arch = "x86_64")]
    Avx512,
    /// AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    Avx2,
    /// The compilation target's baseline.
    Base,
}

impl Isa {
    /// The baseline, which every processor of the target runs.
    pub const BASE: Isa = Isa(Level::Base);

    /// The widest this processor runs, or a narrower one named by the environment variable
    /// `ILLUM_SIMD` (`avx2` or `baseline`, for comparing them; any other value sets no cap).
    /// Decided once per process.
    #[inline]
    #[must_use]
    pub fn detect() -> Isa {
        static CHOICE: OnceLock<Isa> = OnceLock::new();
        *CHOICE.get_or_init(|| {
            let cap = std::env::var("ILLUM_SIMD").unwrap_or_default();
            let widest = Isa::available()[0];
            match cap.as_str() {
                "baseline" => Isa::BASE,
                #[cfg(target_arch = "x86_64")]
                "avx2" if widest.0 == Level::Avx512 => Isa(Level::Avx2),
                _ => widest,
            }
        })
    }

    /// Every instruction set this processor runs, the widest first (the baseline last, always).
    #[must_use]
    pub fn available() -> Vec<Isa> {
        let mut v = Vec::new();
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("avx512f")
                && std::is_x86_feature_detected!("avx512vl")
                && std::is_x86_feature_detected!("avx512bw")
                && std::is_x86_feature_detected!("avx512dq")
            {
                v.push(Isa(Level::Avx512));
            }
            if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
                v.push(Isa(Level::Avx2));
            }
        }
        v.push(Isa::BASE);
        v
    }

    /// Which instruction set this is.
    #[inline(always)]
    #[must_use]
    pub const fn level(self) -> Level {
        self.0
    }

    /// The `Isa` of `level` without asking the processor: for the copies that
    /// [`multiversion!`](crate::multiversion) compiles for `level`, which run only where it was
    /// checked.
    ///
    /// # Safety
    ///
    /// The processor must have the instructions of `level`.
    #[doc(hidden)]
    #[allow(unsafe_code)]
    #[inline(always)]
    #[must_use]
    pub const unsafe fn new_unchecked(level: Level) -> Isa {
        Isa(level)
    }
}

impl fmt::Debug for Isa {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.fmt(f)
    }
}

/// Compiles a free function once per instruction set of [`Isa`] (AVX-512, AVX2 with FMA, the
/// baseline: `#[target_feature]` copies on x86-64) and defines it as a safe function that
/// calls the copy of the `Isa` passed as its first parameter; see the [module
/// documentation](crate::isa) for an example.
///
/// The first parameter, of type [`Isa`], names the instruction set inside the body: there it is
/// the copy's own, a constant, so that code inlined into the copy (`#[inline(always)]`) can
/// choose intrinsics by [`Isa::level`] at no cost. The other parameters are plain identifiers;
/// generic parameters (lifetimes, types with bounds, consts) may be given if every one can be
/// inferred from the parameters and the return type, and their bounds have no parentheses (no
/// `Fn(..)` bounds; take `impl Fn(..)` parameters instead); no `where` clause, no `self`.
///
/// Attributes written before the function (documentation, `#[must_use]`) go on the dispatcher,
/// which is always `#[inline(always)]`: a call with a constant `Isa` (inside another copy)
/// becomes a direct call of the matching copy. Inner attributes (`#![inline(never)]`) before
/// them go on every copy.
#[macro_export]
macro_rules! multiversion {
    (
        $(#![$copy:meta])*
        $(#[$attr:meta])*
        $vis:vis fn $name:ident $($rest:tt)*
    ) => {
        $crate::multiversion!(@generics [$([$copy])*] [$([$attr])*] [$vis] $name [] $($rest)*);
    };
    // The generics: every token up to the parameter list.
    (@generics $copy:tt $attr:tt $vis:tt $name:ident [$($gen:tt)*] ($($params:tt)*) $($rest:tt)*) => {
        $crate::multiversion!(@emit $copy $attr $vis $name [$($gen)*] ($($params)*) $($rest)*);
    };
    (@generics $copy:tt $attr:tt $vis:tt $name:ident [$($gen:tt)*] $next:tt $($rest:tt)*) => {
        $crate::multiversion!(@generics $copy $attr $vis $name [$($gen)* $next] $($rest)*);
    };
    (
        @emit [$([$copy:meta])*] [$([$attr:meta])*] [$vis:vis] $name:ident [$($gen:tt)*]
        ($isa:ident : $isa_ty:ty $(, $arg:ident : $ty:ty)* $(,)?) $(-> $ret:ty)? $body:block
    ) => {
        $(#[$attr])*
        #[inline(always)]
        #[allow(unsafe_code)]
        $vis fn $name $($gen)* ($isa: $isa_ty $(, $arg: $ty)*) $(-> $ret)? {
            #[cfg(target_arch = "x86_64")]
            #[target_feature(enable = "avx512f,avx512vl,avx512bw,avx512dq")]
            $(#[$copy])*
            fn __multiversion_avx512 $($gen)* ($($arg: $ty),*) $(-> $ret)? {
                // SAFETY: this copy runs only where the processor has AVX-512 (the dispatcher
                // below calls it for an `Isa` of that level).
                #[allow(unused_variables)]
                let $isa: $isa_ty = unsafe { $crate::isa::Isa::new_unchecked($crate::isa::Level::Avx512) };
                $body
            }
            #[cfg(target_arch = "x86_64")]
            #[target_feature(enable = "avx2,fma")]
            $(#[$copy])*
            fn __multiversion_avx2 $($gen)* ($($arg: $ty),*) $(-> $ret)? {
                // SAFETY: as above, for AVX2 and FMA.
                #[allow(unused_variables)]
                let $isa: $isa_ty = unsafe { $crate::isa::Isa::new_unchecked($crate::isa::Level::Avx2) };
                $body
            }
            $(#[$copy])*
            fn __multiversion_base $($gen)* ($($arg: $ty),*) $(-> $ret)? {
                #[allow(unused_variables)]
                let $isa: $isa_ty = $crate::isa::Isa::BASE;
                $body
            }
            match $crate::isa::Isa::level($isa) {
                // SAFETY: an `Isa` of this level exists, so the processor has AVX-512 (an `Isa`
                // is made only after checking, `Isa::detect` and `Isa::available`), all that
                // calling a function compiled for those features asks.
                #[cfg(target_arch = "x86_64")]
                $crate::isa::Level::Avx512 => unsafe { __multiversion_avx512($($arg),*) },
                // SAFETY: as above, for AVX2 and FMA.
                #[cfg(target_arch = "x86_64")]
                $crate::isa::Level::Avx2 => unsafe { __multiversion_avx2($($arg),*) },
                $crate::isa::Level::Base => __multiversion_base($($arg),*),
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    crate::multiversion! {
        /// The level the copy was compiled for, as it sees it.
        fn own_level(isa: Isa) -> Level {
            isa.level()
        }
    }

    crate::multiversion! {
        #![inline(never)]
        /// `a * b + c` with one rounding, in every lane; generic in the length.
        fn fused<'a, const N: usize>(isa: Isa, a: &'a [f32; N], b: &[f32; N], c: [f32; N]) -> [f32; N] {
            let _ = isa;
            std::array::from_fn(|i| a[i].mul_add(b[i], c[i]))
        }
    }

    #[test]
    fn each_copy_sees_its_own_level_and_the_baseline_is_always_there() {
        let all = Isa::available();
        assert_eq!(all.last(), Some(&Isa::BASE));
        assert!(all.contains(&Isa::detect()));
        for isa in all {
            assert_eq!(own_level(isa), isa.level());
        }
    }

    #[test]
    fn mul_add_rounds_once_on_every_copy() {
        // (1 + 2^-12)^2 = 1 + 2^-11 + 2^-24: the 2^-24 is lost when the product is rounded
        // first (the ulp of 1 is 2^-23), and kept by a fused multiply-add, which gives
        // 2^-11 + 2^-24 after subtracting 1.
        let x = 1.0 + f32::powi(2.0, -12);
        let fused_exact = f32::powi(2.0, -11) + f32::powi(2.0, -24);
        for isa in Isa::available() {
            assert_eq!(fused(isa, &[x; 3], &[x; 3], [-1.0; 3]), [fused_exact; 3], "{isa:?}");
        }
        assert_ne!(x * x - 1.0, fused_exact, "the unfused product rounds");
    }
}
