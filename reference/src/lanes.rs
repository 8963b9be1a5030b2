//! Lanes: `N` values of one quantity side by side in an array, each step of a computation a
//! loop over them with no branch, which the compiler runs in vector registers (the inner
//! test's four lanes of f64, the counter generator's eight of integers and f32).

/// `[f(0), …, f(N − 1)]`, always inlined: `std::array::from_fn` leaves its larger instances as
/// calls, compiled without the vector features of the judge's AVX2 copy.
#[inline(always)]
pub(crate) fn each<T: Copy + Default, const N: usize>(mut f: impl FnMut(usize) -> T) -> [T; N] {
    let mut out = [T::default(); N];
    for (i, o) in out.iter_mut().enumerate() {
        *o = f(i);
    }
    out
}

/// Three arrays of lanes, component `c` lane `i` being `f(c, i)`.
#[inline(always)]
pub(crate) fn each3<T: Copy + Default, const N: usize>(
    f: impl Fn(usize, usize) -> T,
) -> [[T; N]; 3] {
    [each(|i| f(0, i)), each(|i| f(1, i)), each(|i| f(2, i))]
}

/// `N` four-component rows as four arrays of lanes: `rows[i][c]` at `[c][i]`. Four lanes on
/// x86-64 go through SSE's 4 × 4 transposition (four loads, eight shuffles), where the
/// compiler's own choice is a load and three inserts for every component.
#[inline(always)]
pub(crate) fn columns<const N: usize>(rows: [[f32; 4]; N]) -> [[f32; N]; 4] {
    #[cfg(target_arch = "x86_64")]
    if N == 4 {
        use std::arch::x86_64::{
            _mm_loadu_ps, _mm_movehl_ps, _mm_movelh_ps, _mm_storeu_ps, _mm_unpackhi_ps,
            _mm_unpacklo_ps,
        };
        let mut out = [[0.0f32; N]; 4];
        // SAFETY: with N = 4 both arrays are 16 f32s, read and written in bounds; SSE is
        // part of baseline x86-64.
        #[allow(unused_unsafe)]
        unsafe {
            let r = rows.as_ptr().cast::<f32>();
            let (r0, r1) = (_mm_loadu_ps(r), _mm_loadu_ps(r.add(4)));
            let (r2, r3) = (_mm_loadu_ps(r.add(8)), _mm_loadu_ps(r.add(12)));
            let (t0, t1) = (_mm_unpacklo_ps(r0, r1), _mm_unpacklo_ps(r2, r3));
            let (t2, t3) = (_mm_unpackhi_ps(r0, r1), _mm_unpackhi_ps(r2, r3));
            let o = out.as_mut_ptr().cast::<f32>();
            _mm_storeu_ps(o, _mm_movelh_ps(t0, t1));
            _mm_storeu_ps(o.add(4), _mm_movehl_ps(t1, t0));
            _mm_storeu_ps(o.add(8), _mm_movelh_ps(t2, t3));
            _mm_storeu_ps(o.add(12), _mm_movehl_ps(t3, t2));
        }
        return out;
    }
    let mut out = [[0.0f32; N]; 4];
    for (i, row) in rows.iter().enumerate() {
        for (c, v) in row.iter().enumerate() {
            out[c][i] = *v;
        }
    }
    out
}
