//! The GLSL wrong variants of the exported solution, one per slip of the catalogue: shared by
//! `tests/suite/diagnosis.rs` (each must be diagnosed as its slip), `tests/suite/grade.rs` and the class
//! that `examples/make_class.rs` builds for the grading benchmark.

/// (slip, file, from, to): the exported solution's `file` with `from` replaced by `to`.
pub const GLSL_VARIANTS: &[(&str, &str, &str, &str)] = &[
    ("normal-not-normalised", "phong.frag", "vec3 n = normalize(normal_in_eye_space);", "vec3 n = normal_in_eye_space;"),
    ("light-not-from-point", "phong.frag", "vec3 l = normalize(light_in_eye_space - position_in_eye_space);", "vec3 l = normalize(light_in_eye_space);"),
    ("view-vector-reversed", "phong.frag", "vec3 v = normalize(-position_in_eye_space);", "vec3 v = normalize(position_in_eye_space);"),
    ("half-vector-from-one", "phong.frag", "vec3 h = normalize(l + v);", "vec3 h = normalize(1 + v);"),
    ("half-vector-not-normalised", "phong.frag", "vec3 h = normalize(l + v);", "vec3 h = l + v;"),
    ("reflection-instead-of-half-vector", "phong.frag", "float x = max(dot(h, n), 0.0);", "float x = max(dot(reflect(-l, n), v), 0.0);"),
    ("specular-base-unclamped", "phong.frag", "float x = max(dot(h, n), 0.0);", "float x = dot(h, n);"),
    ("exponent-missing", "phong.frag", "pow(x, s)", "x"),
    ("specular-base-rescaled", "phong.frag", "float x = max(dot(h, n), 0.0);", "float x = max(0.5 * dot(h, n) + 0.5, 0.0);"),
    ("diffuse-with-ka", "phong.frag", "kd.rgb * Id.rgb * diffuse", "ka.rgb * Id.rgb * diffuse"),
    ("displaced-in-eye-space-by-eye-normal", "outline.vert", "gl_Position = proj_matrix * (model_view_matrix * vec4(displaced, 1.0));", "vec4 p = model_view_matrix * vec4(vertex, 1.0);\n    if (silhouette) p.xyz += thickness * (normal_matrix * vec4(normal, 0.0)).xyz;\n    gl_Position = proj_matrix * p;"),
    ("diffuse-unclamped", "phong.frag", "float diffuse = max(dot(n, l), 0.0);", "float diffuse = dot(n, l);"),
    ("specular-without-ks-is", "phong.frag", "ks.rgb * Is.rgb * specular", "vec3(specular)"),
    ("diffuse-without-kd-id", "phong.frag", "kd.rgb * Id.rgb * diffuse", "vec3(diffuse)"),
    ("ambient-missing", "phong.frag", "ka.rgb * Ia.rgb + ", ""),
    ("ka-kd-exchanged", "phong.frag", "ka.rgb * Ia.rgb + kd.rgb * Id.rgb", "kd.rgb * Ia.rgb + ka.rgb * Id.rgb"),
    ("ia-id-exchanged", "phong.frag", "ka.rgb * Ia.rgb + kd.rgb * Id.rgb", "ka.rgb * Id.rgb + kd.rgb * Ia.rgb"),
    ("diffuse-coord-not-rescaled", "artsy.frag", "vec2(0.5 * dot(n, l) + 0.5, 0.5)", "vec2(dot(n, l), 0.5)"),
    ("diffuse-coord-clamped-first", "artsy.frag", "vec2(0.5 * dot(n, l) + 0.5, 0.5)", "vec2(0.5 * max(dot(n, l), 0.0) + 0.5, 0.5)"),
    ("specular-coord-rescaled", "artsy.frag", "vec2(specular, 0.5)", "vec2(0.5 * specular + 0.5, 0.5)"),
    ("ramps-exchanged", "artsy.frag", "vec3 d = texture(diffuse_ramp, vec2(0.5 * dot(n, l) + 0.5, 0.5)).rgb;\n    vec3 sp = texture(specular_ramp,", "vec3 d = texture(specular_ramp, vec2(0.5 * dot(n, l) + 0.5, 0.5)).rgb;\n    vec3 sp = texture(diffuse_ramp,"),
    ("silhouette-in-object-space", "outline.vert", "bool silhouette = (dot(left, e) > 0.0) != (dot(right, e) > 0.0);", "bool silhouette = (dot(left_normal, -vertex) > 0.0) != (dot(right_normal, -vertex) > 0.0);"),
    ("fixed-view-direction", "outline.vert", "vec3 e = -position_in_eye_space;", "vec3 e = vec3(0.0, 0.0, 1.0);"),
    ("model-view-as-normal-matrix", "outline.vert", "vec3 left = (normal_matrix * vec4(left_normal, 0.0)).xyz;\n    vec3 right = (normal_matrix * vec4(right_normal, 0.0)).xyz;", "vec3 left = (model_view_matrix * vec4(left_normal, 0.0)).xyz;\n    vec3 right = (model_view_matrix * vec4(right_normal, 0.0)).xyz;"),
    ("silhouette-test-inverted", "outline.vert", "!= (dot(right, e) > 0.0)", "== (dot(right, e) > 0.0)"),
    ("displaced-in-eye-space", "outline.vert", "gl_Position = proj_matrix * (model_view_matrix * vec4(displaced, 1.0));", "vec4 p = model_view_matrix * vec4(vertex, 1.0);\n    if (silhouette) p.xyz += thickness * normal;\n    gl_Position = proj_matrix * p;"),
    ("displaced-in-clip-space", "outline.vert", "gl_Position = proj_matrix * (model_view_matrix * vec4(displaced, 1.0));", "gl_Position = proj_matrix * (model_view_matrix * vec4(vertex, 1.0));\n    if (silhouette) gl_Position.xyz += thickness * normal;"),
    ("eye-normal-on-object-vertex", "outline.vert", "vertex + thickness * normal", "vertex + thickness * (normal_matrix * vec4(normal, 0.0)).xyz"),
    ("thickness-missing", "outline.vert", "vertex + thickness * normal", "vertex + normal"),
    ("every-vertex-displaced", "outline.vert", "vec3 displaced = silhouette ? vertex + thickness * normal : vertex;", "vec3 displaced = vertex + thickness * normal;"),
    ("surface-normals-through-model-view", "phong.vert", "normalize((normal_matrix * vec4(normal, 0.0)).xyz)", "normalize((model_view_matrix * vec4(normal, 0.0)).xyz)"),
    ("no-vertex-displaced", "outline.vert", "vec3 displaced = silhouette ? vertex + thickness * normal : vertex;", "vec3 displaced = vertex;"),
];
