// Shading cases made from a key and an index alone, on the GPU, bit for bit those of
// reference/src/counter.rs (function by function; read the reasons there): integer arithmetic,
// then only exact floating-point operations, so no rounding, fusing or reassociation a
// compiler may apply can change a case.

fn mix32(x0: u32) -> u32 {
    var x = x0;
    x ^= x >> 16u;
    x *= 0x7feb352du;
    x ^= x >> 15u;
    x *= 0x846ca68bu;
    return x ^ (x >> 16u);
}

fn case_base(key: vec2u, index: u32) -> u32 {
    return mix32(index + key.x);
}

fn draw(key: vec2u, base: u32, j: u32) -> u32 {
    return mix32(base ^ (key.y + j * 0x9e3779b9u));
}

fn below(w: u32, n: u32) -> u32 {
    return ((w >> 16u) * n) >> 16u;
}

fn signed_byte(w: u32, k: u32) -> i32 {
    return i32((w >> (8u * k)) & 0xffu) - 128;
}

fn pow2(e: i32) -> f32 {
    return bitcast<f32>(u32(127 + e) << 23u);
}

fn signed_bytes(w: u32) -> vec3i {
    return vec3i(signed_byte(w, 0u), signed_byte(w, 1u), signed_byte(w, 2u));
}

fn cross_i(a: vec3i, b: vec3i) -> vec3i {
    return vec3i(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}

fn dot_i(a: vec3i, b: vec3i) -> i32 {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

fn max_abs(a: vec3i) -> i32 {
    return max(max(abs(a.x), abs(a.y)), abs(a.z));
}

// The number of bits of a positive integer.
fn bit_length(x: i32) -> i32 {
    return i32(firstLeadingBit(u32(x))) + 1;
}

fn away_from_eye(d: vec3i, v: vec3i) -> vec3i {
    let c = cross_i(d, v);
    if dot_i(d, v) < 0 && 16 * max_abs(c) < max_abs(d) * max_abs(v) {
        return -d;
    }
    return d;
}

fn non_zero(a: vec3i, fallback: vec3i) -> vec3i {
    if all(a == vec3i(0)) {
        return fallback;
    }
    return a;
}

fn scaled(a: vec3i, e: i32) -> vec3f {
    return vec3f(a) * pow2(e);
}

// ka and kd, ks and ia, id and is: three words a pair.
fn colour_pair(a: u32, b: u32, c: u32) -> array<vec4f, 2> {
    let s = pow2(-16);
    return array<vec4f, 2>(
        vec4f(f32(a >> 16u) * s, f32(a & 0xffffu) * s, f32(b >> 16u) * s, 1.0),
        vec4f(f32(b & 0xffffu) * s, f32(c >> 16u) * s, f32(c & 0xffffu) * s, 1.0),
    );
}

fn shading_case_at(key: vec2u, index: u32) -> ShadingCase {
    let base = case_base(key, index);
    let kind = draw(key, base, 0u) >> 30u;
    let w1 = draw(key, base, 1u);
    let p = vec3i(
        i32(below(w1, 3072u)) - 1536,
        i32(below(w1 << 16u, 3072u)) - 1536,
        -(1536 + i32(below(draw(key, base, 2u), 18944u))),
    );
    let v = -p;
    let w3 = draw(key, base, 3u);
    let w4 = draw(key, base, 4u);
    let w5 = draw(key, base, 5u);
    let random_offset = non_zero(signed_bytes(w3), vec3i(0, 0, 1));
    var offset = random_offset;
    var normal: vec3i;
    switch kind {
        case 2u: {
            let b = i32(below(w5, 3u)) - 1;
            normal = non_zero(cross_i(random_offset, signed_bytes(w4)) + b * random_offset, random_offset);
        }
        case 3u: {
            var n = non_zero(signed_bytes(w4), vec3i(0, 0, 1));
            let vc = v >> vec3u(4u);
            if dot_i(n, vc) < 0 {
                n = -n;
            }
            let r = 2 * dot_i(n, vc) * n - dot_i(n, n) * vc;
            let shift = u32(max(bit_length(max_abs(r)) - 7, 0));
            let jitter = vec3i(
                i32(below(w5, 7u)) - 3,
                i32(below(w5 << 8u, 7u)) - 3,
                i32(below(w5 << 16u, 7u)) - 3,
            );
            offset = non_zero((r >> vec3u(shift)) + jitter, vec3i(0, 0, 1));
            normal = n;
        }
        default: {
            normal = non_zero(
                vec3i(i32(w4 & 0x7ffu) - 1024, i32((w4 >> 11u) & 0x7ffu) - 1024, i32((w4 >> 21u) & 0x7ffu) - 1024),
                vec3i(0, 0, 1),
            );
        }
    }
    offset = away_from_eye(offset, v);
    let k = i32(below(w3 << 8u, 11u)) - 2;
    let position = scaled(p, -10);
    let light = position + scaled(offset, k - 10);
    let t = i32(below(w5 << 24u, 4u)) - 1;
    let n = scaled(normal, t - bit_length(max_abs(normal)));
    let c0 = colour_pair(draw(key, base, 6u), draw(key, base, 7u), draw(key, base, 8u));
    let c1 = colour_pair(draw(key, base, 9u), draw(key, base, 10u), draw(key, base, 11u));
    let c2 = colour_pair(draw(key, base, 12u), draw(key, base, 13u), draw(key, base, 14u));
    let w15 = draw(key, base, 15u);
    let shininess = min(bitcast<f32>(((127u + below(w15, 10u)) << 23u) | ((w15 & 0xffffu) << 7u)), 1000.0);
    return ShadingCase(
        vec4f(position, 1.0),
        vec4f(n, 0.0),
        Shading(vec4f(light, 1.0), c1[1], c2[0], c2[1], c0[0], c0[1], c1[0], shininess),
    );
}
