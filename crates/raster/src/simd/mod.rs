//! SIMD over pixels: the lane types of [`illume_lane`], which the lighting formulas are
//! written over, re-exported for the pixel loops; and the instruction set the pixel loops
//! run on, chosen once per process ([`Simd`]).
//!
//! The default build targets every x86-64 (SSE2), where [`F32x8`] is two 4-lane halves. On
//! a CPU with AVX2 the tile raster and the per-pixel shading run instead on a lane type over
//! 256-bit registers, compiled into the same binary for AVX2 alone. Both compute the same
//! IEEE operations in the same order, so the image is the same, bit for bit, whichever runs.

#[cfg(target_arch = "x86_64")]
pub(crate) mod avx2;

pub use illume_lane::{
    pow, F32x8, I32x8, Int8, Kernel, Lane, Simd8, Vec3s, Vec3x8, Vector, LANES, POW_MAX_ERROR,
};

use std::sync::atomic::{AtomicU8, Ordering};

/// An instruction set the pixel loops have an instance for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Simd {
    /// The portable lanes of the default build: SSE2 on x86-64 (two instructions per eight
    /// lanes), whatever the build targets elsewhere. Every CPU runs it.
    Portable,
    /// AVX2's 256-bit registers (x86-64 CPUs since 2013–2015).
    Avx2,
}

impl Simd {
    /// Every instruction set, the portable one first.
    pub const ALL: [Simd; 2] = [Simd::Portable, Simd::Avx2];

    /// The name used on the command line and in reports: `portable`, `avx2`.
    pub fn name(self) -> &'static str {
        match self {
            Simd::Portable => "portable",
            Simd::Avx2 => "avx2",
        }
    }

    /// The instruction set of that name.
    pub fn from_name(name: &str) -> Option<Simd> {
        Simd::ALL.into_iter().find(|s| s.name() == name)
    }

    /// Whether this CPU runs it.
    pub fn available(self) -> bool {
        match self {
            Simd::Portable => true,
            #[cfg(target_arch = "x86_64")]
            Simd::Avx2 => avx2::Avx2::detect().is_some(),
            #[cfg(not(target_arch = "x86_64"))]
            Simd::Avx2 => false,
        }
    }

    /// The fastest this CPU runs.
    pub fn best() -> Simd {
        if Simd::Avx2.available() {
            Simd::Avx2
        } else {
            Simd::Portable
        }
    }

    /// The instruction set the pixel loops use: [`Simd::best`] unless [`Simd::set`] chose
    /// another.
    pub fn current() -> Simd {
        match CURRENT.load(Ordering::Relaxed) {
            1 => Simd::Portable,
            2 => Simd::Avx2,
            _ => {
                let best = Simd::best();
                CURRENT.store(best as u8 + 1, Ordering::Relaxed);
                best
            }
        }
    }

    /// Makes `self` the instruction set of every later draw in this process (the images do
    /// not change, only the speed). Fails, changing nothing, where this CPU lacks it.
    pub fn set(self) -> Result<(), Simd> {
        if !self.available() {
            return Err(self);
        }
        CURRENT.store(self as u8 + 1, Ordering::Relaxed);
        Ok(())
    }
}

/// [`Simd::current`] plus one; 0 until chosen.
static CURRENT: AtomicU8 = AtomicU8::new(0);

/// Runs `work` with the lane type of [`Simd::current`]: `work.run::<W>()` compiled for that
/// instruction set (for AVX2, inside a function compiled for AVX2, into which `run` and all
/// it calls must inline: a call left out of line would run each lane operation as a call).
#[inline(always)]
pub(crate) fn dispatch<T: WithLanes>(work: T) -> T::Output {
    #[cfg(target_arch = "x86_64")]
    if Simd::current() == Simd::Avx2 {
        if let Some(proof) = avx2::Avx2::detect() {
            return avx2::with_avx2(proof, work);
        }
    }
    work.run::<F32x8>()
}

/// Work generic over the lane type, for [`dispatch`].
pub(crate) trait WithLanes {
    /// What the work gives.
    type Output;
    /// The work on lanes `W`.
    fn run<W: Simd8>(self) -> Self::Output;
}
