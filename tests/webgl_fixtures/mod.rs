//! Fixtures of the WebGL2 course's fragment shaders: artrender's solution of a term's file with
//! edits, each a way students write correct code, a construct GLSL ES 3.00 refuses, or a slip.
//! `tests/suite/webgl.rs` holds artrender to each verdict; `tests/suite/webgl_compilers.rs`
//! holds artrender's accepting or refusing to what Chromium's WebGL2 and Mesa's OpenGL ES 3.0
//! do with the same text, as the course's build delivers it.

use artrender::glsl::es::solution;
use artrender::glsl::terms::{by_name, Term};
use artrender::reference::lights::SpecularModel;

/// What artrender must make of a fixture.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Expect {
    /// Compiles, and every case passes with this specular model.
    Passes(SpecularModel),
    /// Compiles, the check fails, and the diagnosis names this slip.
    Fails(&'static str),
    /// Refused, with a message containing these words (the real compilers refuse it too).
    Refused(&'static str),
}

/// One fixture.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Fixture {
    /// Its name, for messages.
    pub(crate) name: &'static str,
    /// The term (`spring-2022`).
    pub(crate) term: &'static str,
    /// The file (`phong.frag`).
    pub(crate) file: &'static str,
    /// Edits of the term's solution: every occurrence of the first text replaced by the second.
    pub(crate) edits: &'static [(&'static str, &'static str)],
    /// The verdict.
    pub(crate) expect: Expect,
}

impl Fixture {
    /// The term.
    pub(crate) fn term(&self) -> &'static Term {
        by_name(self.term).expect("a term")
    }

    /// The fixture's text: the solution with its edits (each of which must apply).
    pub(crate) fn text(&self) -> String {
        let mut text = solution(self.term(), self.file).expect("a solution");
        for (from, to) in self.edits {
            assert!(
                text.contains(from),
                "{}: {} has no {from:?}",
                self.name,
                self.file
            );
            text = text.replace(from, to);
        }
        text
    }

    /// The vertex shader it is linked with: artrender's, in the term's names; the fixture
    /// itself where it is a vertex shader.
    pub(crate) fn vertex(&self) -> String {
        if self.is_vertex() {
            return self.text();
        }
        let vert = self.file.replace(".frag", ".vert");
        solution(self.term(), &vert).expect("a vertex solution")
    }

    /// The fragment shader it is linked with: the fixture, or where it is a vertex shader,
    /// artrender's fragment shader of the pair, in the term's names.
    pub(crate) fn fragment(&self) -> String {
        if !self.is_vertex() {
            return self.text();
        }
        let frag = self.file.replace(".vert", ".frag");
        // Spring 2022's outline.frag (a `vec3` colour) has no solution: one colour, unlit.
        solution(self.term(), &frag).unwrap_or_else(|| {
            "#version 300 es\nprecision mediump float;\nout vec4 fragColor;\nvoid main() {\n    fragColor = vec4(0.0, 0.0, 0.0, 1.0);\n}\n".into()
        })
    }

    /// Whether the fixture is a vertex shader (the outline's, normal mapping's).
    pub(crate) fn is_vertex(&self) -> bool {
        self.file.ends_with(".vert")
    }

    /// Whether the fixture is one of normal mapping's files.
    pub(crate) fn is_normal_mapping(&self) -> bool {
        self.file.starts_with("normal.")
    }
}

use Expect::*;
use SpecularModel::{HalfVector, Reflection};

const S22: &str = "spring-2022";
const F22: &str = "fall-2022";

/// The half vector instead of the reflection vector.
const HALF: &[(&str, &str)] = &[
    ("vec3 r = reflect(-l, n);", "vec3 h = normalize(l + e);"),
    ("max(dot(e, r), 0.0)", "max(dot(n, h), 0.0)"),
];

/// Every fixture.
pub(crate) const FIXTURES: &[Fixture] = &[
    Fixture { name: "the solution", term: S22, file: "phong.frag", edits: &[], expect: Passes(Reflection) },
    Fixture { name: "the toon solution", term: S22, file: "toon.frag", edits: &[], expect: Passes(Reflection) },
    Fixture { name: "the half vector", term: S22, file: "phong.frag", edits: HALF, expect: Passes(HalfVector) },
    Fixture { name: "the toon half vector", term: S22, file: "toon.frag", edits: HALF, expect: Passes(HalfVector) },
    Fixture { name: "Fall 2022's toon with a texture", term: "fall-2022", file: "toon.frag", edits: &[], expect: Passes(Reflection) },
    Fixture { name: "Spring 2023's toon", term: "spring-2023", file: "toon.frag", edits: &[], expect: Passes(Reflection) },
    Fixture { name: "Fall 2023's myphong", term: "fall-2023", file: "myphong.frag", edits: HALF, expect: Passes(HalfVector) },
    Fixture { name: "Spring 2024's toon", term: "spring-2024", file: "toon.frag", edits: &[], expect: Passes(Reflection) },
    Fixture { name: "Fall 2024's myphong", term: "fall-2024", file: "myphong.frag", edits: &[], expect: Passes(Reflection) },
    Fixture { name: "CRLF line endings", term: S22, file: "phong.frag", edits: &[("\n", "\r\n")], expect: Passes(Reflection) },
    Fixture { name: "float literals with an f suffix", term: S22, file: "phong.frag", edits: &[("0.0", "0.0f")], expect: Passes(Reflection) },
    Fixture { name: "MAX_LIGHTS by #define", term: S22, file: "phong.frag", edits: &[("const int MAX_LIGHTS = 16;", "#define MAX_LIGHTS 16")], expect: Passes(Reflection) },
    Fixture { name: "highp", term: S22, file: "phong.frag", edits: &[("precision mediump float;", "precision highp float;\nprecision highp int;")], expect: Passes(Reflection) },
    Fixture { name: "precision under #ifdef GL_ES", term: S22, file: "phong.frag", edits: &[("precision mediump float;", "#ifdef GL_ES\nprecision mediump float;\n#endif")], expect: Passes(Reflection) },
    Fixture { name: "a comment before #version", term: S22, file: "phong.frag", edits: &[("#version 300 es", "// my Phong shader\n#version 300 es")], expect: Passes(Reflection) },
    Fixture { name: "a block comment before #version, removed by Fall 2022's build", term: "fall-2022", file: "toon.frag", edits: &[("#version 300 es", "/* my toon shader */\n#version 300 es")], expect: Passes(Reflection) },
    Fixture {
        name: "the point light tested first",
        term: S22,
        file: "phong.frag",
        edits: &[
            ("if (lightTypes[i] == DIRECTIONAL_LIGHT)", "if (lightTypes[i] == POINT_LIGHT)"),
            ("            l = normalize(lightPositions[i]);\n        else\n            l = normalize(lightPositions[i] - vertPosition);", "            l = normalize(lightPositions[i] - vertPosition);\n        else\n            l = normalize(lightPositions[i]);"),
        ],
        expect: Passes(Reflection),
    },
    Fixture { name: "clamp instead of max", term: S22, file: "phong.frag", edits: &[("max(dot(n, l), 0.0)", "clamp(dot(n, l), 0.0, 1.0)")], expect: Passes(Reflection) },
    Fixture { name: "the colour written whole", term: S22, file: "phong.frag", edits: &[("    fragColor = vertColor;\n    fragColor.rgb *= illumination;", "    fragColor = vec4(vertColor.rgb * illumination, vertColor.a);")], expect: Passes(Reflection) },
    Fixture { name: "a swizzled write in order", term: S22, file: "phong.frag", edits: &[("fragColor.rgb *= illumination;", "fragColor.rgb = fragColor.rgb * illumination.rgb;")], expect: Passes(Reflection) },
    Fixture {
        name: "a helper function per light",
        term: S22,
        file: "phong.frag",
        edits: &[
            ("void main()\n{", "vec3 lightVector(int i)\n{\n    if (lightTypes[i] == DIRECTIONAL_LIGHT)\n        return normalize(lightPositions[i]);\n    return normalize(lightPositions[i] - vertPosition);\n}\n\nvoid main()\n{"),
            ("        vec3 l;\n        if (lightTypes[i] == DIRECTIONAL_LIGHT)\n            l = normalize(lightPositions[i]);\n        else\n            l = normalize(lightPositions[i] - vertPosition);", "        vec3 l = lightVector(i);"),
        ],
        expect: Passes(Reflection),
    },
    Fixture {
        name: "a switch on the light type",
        term: S22,
        file: "phong.frag",
        edits: &[("        vec3 l;\n        if (lightTypes[i] == DIRECTIONAL_LIGHT)\n            l = normalize(lightPositions[i]);\n        else\n            l = normalize(lightPositions[i] - vertPosition);", "        vec3 l;\n        switch (lightTypes[i]) {\n            case DIRECTIONAL_LIGHT:\n                l = normalize(lightPositions[i]);\n                break;\n            default:\n                l = normalize(lightPositions[i] - vertPosition);\n        }")],
        expect: Passes(Reflection),
    },
    Fixture {
        name: "a ternary on the light type",
        term: S22,
        file: "phong.frag",
        edits: &[("        vec3 l;\n        if (lightTypes[i] == DIRECTIONAL_LIGHT)\n            l = normalize(lightPositions[i]);\n        else\n            l = normalize(lightPositions[i] - vertPosition);", "        vec3 l = lightTypes[i] == DIRECTIONAL_LIGHT ? normalize(lightPositions[i]) : normalize(lightPositions[i] - vertPosition);")],
        expect: Passes(Reflection),
    },
    Fixture {
        name: "a loop to MAX_LIGHTS that breaks at numLights",
        term: S22,
        file: "phong.frag",
        edits: &[("    for (int i = 0; i < numLights; i++)\n    {", "    for (int i = 0; i < MAX_LIGHTS; i++)\n    {\n        if (i >= numLights) break;")],
        expect: Passes(Reflection),
    },
    Fixture {
        name: "an inout helper, declared before main and defined after",
        term: S22,
        file: "phong.frag",
        edits: &[
            ("void main()\n{", "void addLight(inout vec3 sum, vec3 n, vec3 e, int i);\n\nvoid main()\n{"),
            ("        vec3 l;\n        if (lightTypes[i] == DIRECTIONAL_LIGHT)\n            l = normalize(lightPositions[i]);\n        else\n            l = normalize(lightPositions[i] - vertPosition);\n        vec3 r = reflect(-l, n);\n        float diffuse = max(dot(n, l), 0.0);\n        float specular = pow(max(dot(e, r), 0.0), shininess);\n        illumination += kAmbient * ambientIntensities[i]\n            + diffuse * kDiffuse * diffuseIntensities[i]\n            + specular * kSpecular * specularIntensities[i];", "        addLight(illumination, n, e, i);"),
            ("    fragColor.rgb *= illumination;\n}", "    fragColor.rgb *= illumination;\n}\n\nvoid addLight(inout vec3 sum, vec3 n, vec3 e, int i)\n{\n    vec3 l = lightTypes[i] == DIRECTIONAL_LIGHT ? normalize(lightPositions[i]) : normalize(lightPositions[i] - vertPosition);\n    vec3 r = reflect(-l, n);\n    sum += kAmbient * ambientIntensities[i] + max(dot(n, l), 0.0) * kDiffuse * diffuseIntensities[i] + pow(max(dot(e, r), 0.0), shininess) * kSpecular * specularIntensities[i];\n}"),
        ],
        expect: Passes(Reflection),
    },
    Fixture { name: "a function-like macro", term: S22, file: "phong.frag", edits: &[("#define POINT_LIGHT 0", "#define POINT_LIGHT 0\n#define POSITIVE(x) max(x, 0.0)"), ("max(dot(n, l), 0.0)", "POSITIVE(dot(n, l))")], expect: Passes(Reflection) },
    Fixture { name: "uniforms declared two to a line, with precision", term: S22, file: "phong.frag", edits: &[("uniform vec3 kAmbient;\nuniform vec3 kDiffuse;", "uniform mediump vec3 kAmbient, kDiffuse;")], expect: Passes(Reflection) },
    Fixture { name: "the output with a location and precision", term: S22, file: "phong.frag", edits: &[("out vec4 fragColor;", "layout(location = 0) out highp vec4 fragColor;")], expect: Passes(Reflection) },
    Fixture { name: "literals written short", term: S22, file: "phong.frag", edits: &[("vec3 illumination = vec3(0.0);", "vec3 illumination = vec3(.0) * 1e0;")], expect: Passes(Reflection) },
    Fixture { name: "a constant vector and a local array", term: S22, file: "phong.frag", edits: &[("const int MAX_LIGHTS = 16;", "const int MAX_LIGHTS = 16;\nconst vec3 BLACK = vec3(0.0);"), ("vec3 illumination = vec3(0.0);", "vec3 terms[2];\n    terms[0] = BLACK;\n    vec3 illumination = terms[0];")], expect: Passes(Reflection) },
    Fixture { name: "a while loop", term: S22, file: "phong.frag", edits: &[("    for (int i = 0; i < numLights; i++)\n    {", "    int i = 0;\n    while (i < numLights)\n    {"), ("            + specular * kSpecular * specularIntensities[i];\n    }", "            + specular * kSpecular * specularIntensities[i];\n        i++;\n    }")], expect: Passes(Reflection) },
    // What GLSL ES 3.00 refuses.
    Fixture { name: "an int where a float is needed", term: S22, file: "phong.frag", edits: &[("max(dot(n, l), 0.0)", "max(dot(n, l), 0)")], expect: Refused("is an int where a float is needed") },
    Fixture { name: "an int times a vector", term: S22, file: "phong.frag", edits: &[("vec3 illumination = vec3(0.0);", "vec3 illumination = vec3(0.0) * 2;")], expect: Refused("is an int where a float is needed") },
    Fixture { name: "an int variable as a float", term: S22, file: "phong.frag", edits: &[("float diffuse = max(dot(n, l), 0.0);", "float diffuse = max(dot(n, l), 0.0) + float(i) - float(i);\n        float count = numLights;")], expect: Refused("is an integer where a float is needed") },
    Fixture { name: "no default precision", term: S22, file: "phong.frag", edits: &[("precision mediump float;", "")], expect: Refused("no default precision for float") },
    Fixture { name: "texture2D", term: S22, file: "toon.frag", edits: &[("texture(diffuseRamp", "texture2D(diffuseRamp")], expect: Refused("is GLSL ES 1.00's") },
    Fixture { name: "gl_FragColor", term: S22, file: "phong.frag", edits: &[("    fragColor.rgb *= illumination;", "    fragColor.rgb *= illumination;\n    gl_FragColor = fragColor;")], expect: Refused("is GLSL ES 1.00's") },
    Fixture { name: "#version 330", term: S22, file: "phong.frag", edits: &[("#version 300 es", "#version 330")], expect: Refused("WebGL2 compiles #version 300 es") },
    Fixture { name: "a block comment before #version, kept by Spring 2022's build", term: S22, file: "phong.frag", edits: &[("#version 300 es", "/* my Phong shader */\n#version 300 es")], expect: Refused("must be the first thing WebGL2 reads") },
    Fixture { name: "a uniform assigned", term: S22, file: "phong.frag", edits: &[("    vec3 n = normalize(vertNormal);", "    shininess = 2.0;\n    vec3 n = normalize(vertNormal);")], expect: Refused("which a shader cannot assign to") },
    Fixture { name: "a missing semicolon", term: S22, file: "phong.frag", edits: &[("vec3 n = normalize(vertNormal);", "vec3 n = normalize(vertNormal)")], expect: Refused("expected `;`") },
    Fixture { name: "an input no vertex shader writes", term: S22, file: "phong.frag", edits: &[("in vec4 vertColor;", "in vec4 vertColor;\nin vec3 vertTangent;"), ("vec3 n = normalize(vertNormal);", "vec3 n = normalize(vertNormal + 0.0 * vertTangent);")], expect: Refused("does not write it") },
    // Slips: accepted, and wrong.
    Fixture { name: "the point light's vector for both types", term: S22, file: "phong.frag", edits: &[("if (lightTypes[i] == DIRECTIONAL_LIGHT)", "if (lightTypes[i] == 7)")], expect: Fails("the point light's vector for both types") },
    Fixture { name: "the directional light's vector for both types", term: S22, file: "phong.frag", edits: &[("if (lightTypes[i] == DIRECTIONAL_LIGHT)", "if (true)")], expect: Fails("the directional light's vector for both types") },
    Fixture { name: "a loop over MAX_LIGHTS", term: S22, file: "phong.frag", edits: &[("i < numLights", "i < MAX_LIGHTS")], expect: Fails("the loop over MAX_LIGHTS") },
    Fixture { name: "the normal not normalised", term: S22, file: "phong.frag", edits: &[("vec3 n = normalize(vertNormal);", "vec3 n = vertNormal;")], expect: Fails("the normal not normalised") },
    Fixture { name: "the vertex colour dropped", term: S22, file: "phong.frag", edits: &[("fragColor = vertColor;", "fragColor = vec4(1.0);")], expect: Fails("the vertex colour dropped") },
    Fixture { name: "channels swizzled", term: S22, file: "phong.frag", edits: &[("fragColor.rgb *= illumination;", "fragColor.rbg *= illumination;")], expect: Fails("the channels swizzled (rbg)") },
    Fixture { name: "the ambient term left out", term: S22, file: "phong.frag", edits: &[("illumination += kAmbient * ambientIntensities[i]\n            + diffuse", "illumination += diffuse")], expect: Fails("the ambient term left out") },
    Fixture { name: "the eye vector from the origin", term: S22, file: "phong.frag", edits: &[("vec3 e = normalize(eyePosition - vertPosition);", "vec3 e = normalize(-vertPosition);")], expect: Fails("the eye at the origin") },
    Fixture { name: "the diffuse ramp coordinate clamped before rescaling", term: S22, file: "toon.frag", edits: &[("float diffuse = 0.5 * dot(n, l) + 0.5;", "float diffuse = 0.5 * max(dot(n, l), 0.0) + 0.5;")], expect: Fails("the diffuse ramp coordinate clamped before rescaling") },
    Fixture { name: "the ramps exchanged", term: S22, file: "toon.frag", edits: &[("texture(diffuseRamp", "texture(SWAP"), ("texture(specularRamp", "texture(diffuseRamp"), ("texture(SWAP", "texture(specularRamp")], expect: Fails("the ramps exchanged") },
    Fixture { name: "the light vector reversed", term: S22, file: "phong.frag", edits: &[("normalize(lightPositions[i] - vertPosition)", "normalize(vertPosition - lightPositions[i])"), ("l = normalize(lightPositions[i]);", "l = normalize(-lightPositions[i]);")], expect: Fails("the light vector reversed") },
    Fixture { name: "the eye vector reversed", term: S22, file: "phong.frag", edits: &[("vec3 e = normalize(eyePosition - vertPosition);", "vec3 e = normalize(vertPosition - eyePosition);")], expect: Fails("the eye vector reversed") },
    Fixture { name: "the ambient term counted once", term: S22, file: "phong.frag", edits: &[("    vec3 illumination = vec3(0.0);", "    vec3 illumination = kAmbient * ambientIntensities[0];"), ("illumination += kAmbient * ambientIntensities[i]\n            + diffuse", "illumination += diffuse")], expect: Fails("the ambient term counted once") },
    Fixture { name: "the green and red of the illumination exchanged", term: S22, file: "phong.frag", edits: &[("fragColor.rgb *= illumination;", "fragColor.rgb *= illumination.grb;")], expect: Fails("the channels swizzled (grb)") },
    Fixture { name: "the diffuse ramp read at n·l", term: S22, file: "toon.frag", edits: &[("float diffuse = 0.5 * dot(n, l) + 0.5;", "float diffuse = dot(n, l);")], expect: Fails("the diffuse ramp coordinate not rescaled") },
    Fixture { name: "the specular ramp coordinate rescaled", term: S22, file: "toon.frag", edits: &[("texture(specularRamp, vec2(specular, 0.0))", "texture(specularRamp, vec2(0.5 * specular + 0.5, 0.0))")], expect: Fails("the specular ramp coordinate rescaled") },
    Fixture { name: "the point light's vector for both, with clamp and the half vector", term: S22, file: "phong.frag", edits: &[("max(dot(n, l), 0.0)", "clamp(dot(l, n), 0.0, 1.0)"), ("vec3 r = reflect(-l, n);", "vec3 h = normalize(e + l);"), ("max(dot(e, r), 0.0)", "max(dot(h, n), 0.0)"), ("if (lightTypes[i] == DIRECTIONAL_LIGHT)", "if (lightTypes[i] == 7)")], expect: Fails("the point light's vector for both types") },
    Fixture { name: "Fall 2024's myphong with its loop over MAX_LIGHTS", term: "fall-2024", file: "myphong.frag", edits: &[("i < numLights", "i < MAX_LIGHTS")], expect: Fails("the loop over MAX_LIGHTS") },
    Fixture { name: "the intensities exchanged", term: S22, file: "phong.frag", edits: &[("diffuse * kDiffuse * diffuseIntensities[i]", "diffuse * kDiffuse * specularIntensities[i]"), ("specular * kSpecular * specularIntensities[i]", "specular * kSpecular * diffuseIntensities[i]")], expect: Fails("the diffuse and specular intensities exchanged") },
    Fixture { name: "the texture dropped", term: "fall-2022", file: "toon.frag", edits: &[("if (useTexture != 0) fragColor *= texture(textureImage, uv);", "")], expect: Fails("the texture left out") },
    Fixture { name: "the texture replacing the colour", term: "fall-2022", file: "toon.frag", edits: &[("if (useTexture != 0) fragColor *= texture(textureImage, uv);", "if (useTexture != 0) fragColor = texture(textureImage, uv);")], expect: Fails("the texture replacing the colour") },
    Fixture { name: "the texture always on", term: "fall-2022", file: "toon.frag", edits: &[("if (useTexture != 0) fragColor *=", "fragColor *=")], expect: Fails("the texture always on") },
    // The inflated outline (a vertex shader, linked with artrender's outline.frag).
    Fixture { name: "the outline solution", term: F22, file: "outline.vert", edits: &[], expect: Passes(Reflection) },
    Fixture { name: "Fall 2024's outline", term: "fall-2024", file: "outline.vert", edits: &[], expect: Passes(Reflection) },
    Fixture { name: "the outline by viewMatrix * modelMatrix", term: F22, file: "outline.vert", edits: &[("vec4 viewPosition = viewMatrix * vec4(worldPosition, 1);", "vec4 viewPosition = viewMatrix * modelMatrix * vec4(position, 1);")], expect: Passes(Reflection) },
    Fixture { name: "the outline without the world normal normalised", term: F22, file: "outline.vert", edits: &[("normalize((normalMatrix * vec4(normal, 0)).xyz)", "(normalMatrix * vec4(normal, 0)).xyz")], expect: Passes(Reflection) },
    Fixture { name: "the outline by a vec2 direction", term: F22, file: "outline.vert", edits: &[("    viewNormal.z = 0.0;\n    viewNormal = normalize(viewNormal);\n", ""), ("viewPosition.xyz += thickness * viewNormal;", "viewPosition.xy += thickness * normalize(viewNormal.xy);")], expect: Passes(Reflection) },
    Fixture { name: "the outline by mat3(viewMatrix)", term: F22, file: "outline.vert", edits: &[("(viewMatrix * vec4(worldNormal, 0)).xyz", "mat3(viewMatrix) * worldNormal")], expect: Passes(Reflection) },
    Fixture { name: "the outline through a helper function", term: F22, file: "outline.vert", edits: &[("void main()", "vec3 outward(vec3 n) { return normalize(vec3(n.xy, 0.0)); }\n\nvoid main()"), ("    viewNormal.z = 0.0;\n    viewNormal = normalize(viewNormal);\n", "    viewNormal = outward(viewNormal);\n")], expect: Passes(Reflection) },
    Fixture { name: "the outline projected from a rebuilt vec4", term: F22, file: "outline.vert", edits: &[("gl_Position = projectionMatrix * viewPosition;", "gl_Position = projectionMatrix * vec4(viewPosition.xyz, 1.0);")], expect: Passes(Reflection) },
    Fixture { name: "the outline's thickness an int", term: F22, file: "outline.vert", edits: &[("viewPosition.xyz += thickness * viewNormal;", "viewPosition.xyz += 1 * viewNormal;")], expect: Refused("implicit") },
    Fixture { name: "the view normal's z left in", term: F22, file: "outline.vert", edits: &[("    viewNormal.z = 0.0;\n", "")], expect: Fails("the view normal's z left in") },
    Fixture { name: "the mesh inflated in world space", term: F22, file: "outline.vert", edits: &[("    viewPosition.xyz += thickness * viewNormal;\n", ""), ("vec4 viewPosition = viewMatrix * vec4(worldPosition, 1);", "vec4 viewPosition = viewMatrix * vec4(worldPosition + thickness * worldNormal, 1);")], expect: Fails("the view normal's z left in") },
    Fixture { name: "normalize(v); thrown away", term: F22, file: "outline.vert", edits: &[("viewNormal = normalize(viewNormal);", "normalize(viewNormal);")], expect: Fails("the direction not normalised") },
    Fixture { name: "the normal to view space with w = 1", term: F22, file: "outline.vert", edits: &[("vec4(worldNormal, 0)", "vec4(worldNormal, 1)")], expect: Fails("the normal taken to view space as a point") },
    Fixture { name: "the normal through viewMatrix * normalMatrix", term: F22, file: "outline.vert", edits: &[("(viewMatrix * vec4(worldNormal, 0)).xyz", "(viewMatrix * normalMatrix * vec4(normal, 0)).xyz")], expect: Fails("the normal through viewMatrix * normalMatrix") },
    Fixture { name: "the outline moved in clip space", term: F22, file: "outline.vert", edits: &[("    viewPosition.xyz += thickness * viewNormal;\n", ""), ("gl_Position = projectionMatrix * viewPosition;", "gl_Position = projectionMatrix * viewPosition;\n    gl_Position.xy += thickness * viewNormal.xy;")], expect: Fails("the vertex moved after the projection") },
    Fixture { name: "the world normal as the view direction", term: F22, file: "outline.vert", edits: &[("(viewMatrix * vec4(worldNormal, 0)).xyz", "worldNormal")], expect: Fails("the world normal used in view space") },
    Fixture { name: "the mesh inflated in object space", term: F22, file: "outline.vert", edits: &[("    viewPosition.xyz += thickness * viewNormal;\n", ""), ("(modelMatrix * vec4(position, 1)).xyz", "(modelMatrix * vec4(position + thickness * normalize(normal), 1)).xyz")], expect: Fails("the mesh inflated in object space") },
    Fixture { name: "the normal through the model matrix", term: F22, file: "outline.vert", edits: &[("(normalMatrix * vec4(normal, 0))", "(modelMatrix * vec4(normal, 0))")], expect: Fails("the normal through the model matrix") },
    Fixture { name: "the outline's model matrix left out", term: F22, file: "outline.vert", edits: &[("(modelMatrix * vec4(position, 1)).xyz", "position"), ("normalize((normalMatrix * vec4(normal, 0)).xyz)", "normalize(normal)")], expect: Fails("the model matrix left out") },
    Fixture { name: "the thickness hard-coded", term: F22, file: "outline.vert", edits: &[("viewPosition.xyz += thickness * viewNormal;", "viewPosition.xyz += 0.02 * viewNormal;")], expect: Fails("the thickness hard-coded") },
    Fixture { name: "Fall 2024's outline with the thickness hard-coded", term: "fall-2024", file: "outline.vert", edits: &[("viewPosition.xyz += outlineThickness * viewNormal;", "viewPosition.xyz += 0.05 * viewNormal;")], expect: Fails("the thickness hard-coded") },
    // Spring 2022's outline: the edge mesh.
    Fixture { name: "the edge-mesh outline solution", term: S22, file: "outline.vert", edits: &[], expect: Passes(Reflection) },
    Fixture { name: "the edge-mesh outline by mat3(normalMatrix)", term: S22, file: "outline.vert", edits: &[("(normalMatrix * vec4(leftNormal, 0)).xyz", "mat3(normalMatrix) * leftNormal"), ("(normalMatrix * vec4(rightNormal, 0)).xyz", "mat3(normalMatrix) * rightNormal")], expect: Passes(Reflection) },
    Fixture { name: "the edge-mesh silhouette test by a product of the dot products", term: S22, file: "outline.vert", edits: &[("bool silhouette = (dot(left, e) > 0.0) != (dot(right, e) > 0.0);", "bool silhouette = dot(left, e) * dot(right, e) < 0.0;")], expect: Passes(Reflection) },
    Fixture { name: "every edge displaced", term: S22, file: "outline.vert", edits: &[("if (silhouette)", "if (true)")], expect: Fails("every-vertex-displaced") },
    Fixture { name: "the silhouette test with a fixed view direction", term: S22, file: "outline.vert", edits: &[("vec3 e = -(modelViewMatrix * vec4(position, 1)).xyz;", "vec3 e = vec3(0.0, 0.0, 1.0);")], expect: Fails("fixed-view-direction") },
    Fixture { name: "the face normals through the model-view matrix", term: S22, file: "outline.vert", edits: &[("(normalMatrix * vec4(leftNormal, 0))", "(modelViewMatrix * vec4(leftNormal, 0))"), ("(normalMatrix * vec4(rightNormal, 0))", "(modelViewMatrix * vec4(rightNormal, 0))")], expect: Fails("model-view-as-normal-matrix") },
    Fixture { name: "the silhouette test inverted", term: S22, file: "outline.vert", edits: &[("!= (dot(right, e) > 0.0)", "== (dot(right, e) > 0.0)")], expect: Fails("silhouette-test-inverted") },
    Fixture { name: "the edge displaced in eye space", term: S22, file: "outline.vert", edits: &[("    if (silhouette)\n        p += thickness * normal;\n    gl_Position = projectionMatrix * modelViewMatrix * vec4(p, 1);", "    vec4 q = modelViewMatrix * vec4(p, 1);\n    if (silhouette)\n        q.xyz += thickness * normal;\n    gl_Position = projectionMatrix * q;")], expect: Fails("displaced-in-eye-space") },
    Fixture { name: "the edge displaced without the thickness", term: S22, file: "outline.vert", edits: &[("p += thickness * normal;", "p += normal;")], expect: Fails("thickness-missing") },
    Fixture { name: "the silhouette test in object space", term: S22, file: "outline.vert", edits: &[("vec3 e = -(modelViewMatrix * vec4(position, 1)).xyz;", "vec3 e = -position;"), ("(normalMatrix * vec4(leftNormal, 0)).xyz", "leftNormal"), ("(normalMatrix * vec4(rightNormal, 0)).xyz", "rightNormal")], expect: Fails("silhouette-in-object-space") },
    // Normal mapping: the fragment shader.
    Fixture { name: "the normal-mapping solution", term: F22, file: "normal.frag", edits: &[], expect: Passes(Reflection) },
    Fixture { name: "Fall 2024's normal mapping", term: "fall-2024", file: "normal.frag", edits: &[], expect: Passes(Reflection) },
    Fixture { name: "the normal map's normal not normalised", term: F22, file: "normal.frag", edits: &[("normalize(texture(normalMap, uv).rgb * 2.0 - 1.0)", "texture(normalMap, uv).rgb * 2.0 - 1.0")], expect: Passes(Reflection) },
    Fixture { name: "the normal map remapped as (t - 0.5) * 2", term: F22, file: "normal.frag", edits: &[("texture(normalMap, uv).rgb * 2.0 - 1.0", "(texture(normalMap, uv).rgb - 0.5) * 2.0")], expect: Passes(Reflection) },
    Fixture { name: "normal mapping by the half vector", term: F22, file: "normal.frag", edits: HALF, expect: Passes(HalfVector) },
    Fixture { name: "the normal map remapped by an int", term: F22, file: "normal.frag", edits: &[("texture(normalMap, uv).rgb * 2.0 - 1.0", "texture(normalMap, uv).rgb * 2 - 1")], expect: Refused("implicit") },
    Fixture { name: "the normal map not remapped", term: F22, file: "normal.frag", edits: &[("texture(normalMap, uv).rgb * 2.0 - 1.0", "texture(normalMap, uv).rgb")], expect: Fails("the normal map not remapped") },
    Fixture { name: "the normal map ignored", term: F22, file: "normal.frag", edits: &[("    if (useNormalMap != 0)\n        n = normalize(texture(normalMap, uv).rgb * 2.0 - 1.0);\n", "")], expect: Fails("the normal map ignored") },
    Fixture { name: "the normal map always on", term: F22, file: "normal.frag", edits: &[("    if (useNormalMap != 0)\n        n =", "    n =")], expect: Fails("the normal map always on") },
    Fixture { name: "normal mapping's loop over MAX_LIGHTS", term: F22, file: "normal.frag", edits: &[("i < numLights", "i < MAX_LIGHTS")], expect: Fails("the loop over MAX_LIGHTS") },
    Fixture { name: "normal mapping's point light vector for both types", term: F22, file: "normal.frag", edits: &[("if (lightTypes[i] == DIRECTIONAL_LIGHT)", "if (lightTypes[i] == 7)")], expect: Fails("the point light's vector for both types") },
    // Normal mapping: the vertex shader.
    Fixture { name: "the TBN solution", term: F22, file: "normal.vert", edits: &[], expect: Passes(Reflection) },
    Fixture { name: "Fall 2024's TBN", term: "fall-2024", file: "normal.vert", edits: &[], expect: Passes(Reflection) },
    Fixture { name: "the tangent by the normal matrix", term: F22, file: "normal.vert", edits: &[("(modelMatrix * vec4(tangent, 0))", "(normalMatrix * vec4(tangent, 0))")], expect: Passes(Reflection) },
    Fixture { name: "the TBN by inverse", term: F22, file: "normal.vert", edits: &[("transpose(mat3(t, b, n))", "inverse(mat3(t, b, n))")], expect: Passes(Reflection) },
    Fixture { name: "the TBN by rows", term: F22, file: "normal.vert", edits: &[("mat3 tbn = transpose(mat3(t, b, n));", "mat3 tbn = mat3(vec3(t.x, b.x, n.x), vec3(t.y, b.y, n.y), vec3(t.z, b.z, n.z));")], expect: Passes(Reflection) },
    Fixture { name: "the TBN as a row-vector product", term: F22, file: "normal.vert", edits: &[("tbn * worldPosition", "worldPosition * mat3(t, b, n)")], expect: Passes(Reflection) },
    Fixture { name: "the bitangent normalised", term: F22, file: "normal.vert", edits: &[("vec3 b = cross(n, t);", "vec3 b = normalize(cross(n, t));")], expect: Passes(Reflection) },
    Fixture { name: "the TBN left the identity", term: F22, file: "normal.vert", edits: &[("mat3 tbn = transpose(mat3(t, b, n));", "mat3 tbn = mat3(1.0);")], expect: Fails("the TBN matrix left the identity") },
    Fixture { name: "the TBN not transposed", term: F22, file: "normal.vert", edits: &[("mat3 tbn = transpose(mat3(t, b, n));", "mat3 tbn = mat3(t, b, n);")], expect: Fails("the TBN matrix not transposed") },
    Fixture { name: "the TBN in object space", term: F22, file: "normal.vert", edits: &[("normalize((normalMatrix * vec4(normal, 0)).xyz)", "normalize(normal)"), ("normalize((modelMatrix * vec4(tangent, 0)).xyz)", "normalize(tangent)")], expect: Fails("the TBN matrix built in object space") },
    Fixture { name: "no Gram-Schmidt", term: F22, file: "normal.vert", edits: &[("    t = normalize(t - dot(t, n) * n);\n", "")], expect: Fails("the tangent not made orthogonal") },
    Fixture { name: "the bitangent reversed", term: F22, file: "normal.vert", edits: &[("vec3 b = cross(n, t);", "vec3 b = cross(t, n);")], expect: Fails("the bitangent reversed") },
    Fixture { name: "the TBN normal through the model matrix", term: F22, file: "normal.vert", edits: &[("normalize((normalMatrix * vec4(normal, 0)).xyz)", "normalize((modelMatrix * vec4(normal, 0)).xyz)")], expect: Fails("the normal through the model matrix") },
    Fixture { name: "the tangent-space position left in world space", term: F22, file: "normal.vert", edits: &[("tangentVertPosition = tbn * worldPosition;", "tangentVertPosition = worldPosition;")], expect: Fails("the position left in world space") },
    Fixture { name: "the tangent-space position from object space", term: F22, file: "normal.vert", edits: &[("tangentVertPosition = tbn * worldPosition;", "tangentVertPosition = tbn * position;")], expect: Fails("the position from object space") },
    Fixture { name: "the eye left in world space", term: F22, file: "normal.vert", edits: &[("tangentEyePosition = tbn * eyePosition;", "tangentEyePosition = eyePosition;")], expect: Fails("the eye left in world space") },
    Fixture { name: "the lights left in world space", term: F22, file: "normal.vert", edits: &[("tangentLightPositions[i] = tbn * lightPositions[i];", "tangentLightPositions[i] = lightPositions[i];")], expect: Fails("the lights left in world space") },
];
