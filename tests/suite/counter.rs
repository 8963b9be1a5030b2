//! Cases made where they are used: the GPU's `shading_case_at` (shaders/counter.wgsl) and the
//! reference's (reference/src/counter.rs) make the same case, bit for bit in every field, for
//! millions of indices on every adapter, and `k_shading_counter` shades exactly those cases.

use crate::gpu_test;

use artrender::assets::ramps::{builtin_ramp, RampRole};
use artrender::gpu::shaders::ShaderSources;
use artrender::gpu::Gpu;
use artrender::harness::kernels::Kernels;
use artrender::reference::cases::ShadingCase;
use artrender::reference::counter::{key_of, shading_case_at};

/// The fields of a case by name, with their bits, for a message that names what differs.
fn fields(c: &ShadingCase) -> Vec<(String, u32)> {
    let m = &c.shading;
    let mut out = Vec::new();
    let mut push = |name: &str, v: &[f32]| {
        for (k, x) in v.iter().enumerate() {
            out.push((format!("{name}[{k}]"), x.to_bits()));
        }
    };
    push("position_eye", &c.position_eye);
    push("normal_eye", &c.normal_eye);
    push("light_in_eye_space", &m.light_in_eye_space);
    push("ka", &m.ka);
    push("kd", &m.kd);
    push("ks", &m.ks);
    push("ia", &m.ia);
    push("id", &m.id);
    push("is", &m.is);
    push("shininess", &[m.shininess]);
    out
}

fn cases_agree(gpu: &Gpu) {
    let kernels = Kernels::new(gpu, &ShaderSources::builtin()).expect("kernels");
    // Four streams of 1,048,576 cases, one starting near the top of the index range (the
    // index wraps there).
    let streams = [
        (key_of(0, 0), 0u32),
        (key_of(1, 7), 1 << 20),
        (key_of(u64::MAX >> 11, 3), 123_456_789),
        (key_of(42, 1 << 40), u32::MAX - (1 << 19)),
    ];
    let mut checked = 0usize;
    for (key, first) in streams {
        let count = 1 << 20;
        let gpu_cases = kernels
            .run_counter_cases(key, first, count)
            .expect("k_counter_cases");
        assert_eq!(gpu_cases.len(), count);
        for (i, g) in gpu_cases.iter().enumerate() {
            let index = first.wrapping_add(i as u32);
            let r = shading_case_at(key, index);
            if fields(g) != fields(&r) {
                let differ: Vec<String> = fields(g)
                    .iter()
                    .zip(fields(&r))
                    .filter(|(a, b)| a.1 != b.1)
                    .map(|(a, b)| {
                        format!(
                            "{}: GPU {} (0x{:08x}), reference {} (0x{:08x})",
                            a.0,
                            f32::from_bits(a.1),
                            a.1,
                            f32::from_bits(b.1),
                            b.1
                        )
                    })
                    .collect();
                panic!(
                    "case {index} of key {:08x}{:08x} differs: {}",
                    key[0],
                    key[1],
                    differ.join("; ")
                );
            }
        }
        checked += count;
    }
    eprintln!("{checked} cases agree bit for bit");
}

/// `k_shading_counter` shades the cases it makes: its results equal `k_shading`'s on the same
/// cases uploaded.
fn counter_kernel_shades_its_cases(gpu: &Gpu) {
    let kernels = Kernels::new(gpu, &ShaderSources::builtin()).expect("kernels");
    let d = builtin_ramp(RampRole::Diffuse, "toon").unwrap();
    let s = builtin_ramp(RampRole::Specular, "standard").unwrap();
    let key = key_of(9, 2);
    let count = 100_000;
    let made = kernels
        .run_shading_counter(key, 5, count, &d, &s)
        .expect("k_shading_counter");
    let cases: Vec<ShadingCase> = (0..count as u32)
        .map(|i| shading_case_at(key, 5 + i))
        .collect();
    let uploaded = kernels.run_shading(&cases, &d, &s).expect("k_shading");
    assert_eq!(made.len(), count);
    for (i, (a, b)) in made.iter().zip(&uploaded).enumerate() {
        assert_eq!(
            bytemuck::bytes_of(a),
            bytemuck::bytes_of(b),
            "case {i}: k_shading_counter and k_shading differ"
        );
    }
}

/// A counter stream hands its judge every case's result exactly once, each the result the GPU
/// computes for the case the reference makes for its index; its verdict is the lowest.
fn counter_stream_judges_each_case_once(gpu: &Gpu) {
    use std::sync::Mutex;
    let kernels = Kernels::new(gpu, &ShaderSources::builtin()).expect("kernels");
    let d = builtin_ramp(RampRole::Diffuse, "toon").unwrap();
    let s = builtin_ramp(RampRole::Specular, "toon").unwrap();
    let key = key_of(11, 4);
    let count = 300_001;
    // The results of k_shading on uploaded copies of the same cases.
    let cases: Vec<ShadingCase> = (0..count as u32).map(|i| shading_case_at(key, i)).collect();
    let expected = kernels.run_shading(&cases, &d, &s).expect("k_shading");
    let seen = Mutex::new(vec![0u8; count]);
    let verdict = kernels
        .stream_counter(key, count, &d, &s, |first, rs| {
            assert!(
                bytemuck::cast_slice::<_, u8>(rs)
                    == bytemuck::cast_slice::<_, u8>(&expected[first..first + rs.len()]),
                "results at {first}"
            );
            let mut seen = seen.lock().unwrap();
            for n in &mut seen[first..first + rs.len()] {
                *n += 1;
            }
            // Two planted verdicts: the lower is returned.
            [200_000, 123_457]
                .into_iter()
                .find(|i| (first..first + rs.len()).contains(i))
        })
        .expect("stream");
    assert_eq!(verdict, Some(123_457));
    // Judging stops after a verdict's chunk, so only the cases up to it must all be seen once.
    let seen = seen.into_inner().unwrap();
    assert!(
        seen[..123_457].iter().all(|&n| n == 1),
        "every case below the verdict once"
    );
    assert!(seen.iter().all(|&n| n <= 1), "no case twice");
}

gpu_test!(gpu_and_reference_make_the_same_cases, super::cases_agree);
gpu_test!(
    counter_stream_judges_each_case_once,
    super::counter_stream_judges_each_case_once
);
gpu_test!(
    the_counter_kernel_shades_its_own_cases,
    super::counter_kernel_shades_its_cases
);
