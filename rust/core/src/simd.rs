//! Runtime dispatch of hot loops to the widest vector instructions the CPU has.
//!
//! The wheel is built for baseline x86-64 (SSE2). [`dispatch`] runs a closure
//! inside a function compiled with AVX2 + FMA when the CPU supports them, so
//! that the loops the closure inlines are auto-vectorized four lanes wide.
//! This is the only `unsafe` of the core: calling a `#[target_feature]`
//! function is sound exactly when the features are present, which is checked
//! first.

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512vl,avx512dq,avx2,fma")]
fn with_avx512<R>(f: impl FnOnce() -> R) -> R {
    f()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn with_avx2<R>(f: impl FnOnce() -> R) -> R {
    f()
}

/// Run `f`, compiled for AVX2 + FMA if this CPU has them. Mark the closure
/// `#[inline(always)]` so that its body is compiled inside the dispatch.
#[inline(always)]
pub fn dispatch<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f")
            && std::arch::is_x86_feature_detected!("avx512vl")
            && std::arch::is_x86_feature_detected!("avx512dq")
        {
            // SAFETY: the CPU supports every feature `with_avx512` is compiled for.
            #[allow(unsafe_code)]
            return unsafe { with_avx512(f) };
        }
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
            // SAFETY: the CPU supports every feature `with_avx2` is compiled for.
            #[allow(unsafe_code)]
            return unsafe { with_avx2(f) };
        }
    }
    f()
}
