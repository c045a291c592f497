// forcelab-render: lit meshes (Lambert + ambient + a little Blinn-Phong), checkered ground.

struct Globals {
    view_proj: mat4x4<f32>,
    eye: vec4<f32>,
    // xyz: direction the light travels (unit); w unused.
    light_dir: vec4<f32>,
    // x: checker square size (m), y: ground height (m), z: background blend distance (m).
    ground: vec4<f32>,
    background: vec4<f32>,
};

@group(0) @binding(0) var<uniform> g: Globals;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) m0: vec4<f32>,
    @location(3) m1: vec4<f32>,
    @location(4) m2: vec4<f32>,
    @location(5) m3: vec4<f32>,
    @location(6) n0: vec4<f32>,
    @location(7) n1: vec4<f32>,
    @location(8) n2: vec4<f32>,
    @location(9) color: vec4<f32>,
    // x: 1 for the checkered ground, y: specular strength.
    @location(10) params: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
    @location(3) params: vec4<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    let model = mat4x4<f32>(v.m0, v.m1, v.m2, v.m3);
    let normal_matrix = mat3x3<f32>(v.n0.xyz, v.n1.xyz, v.n2.xyz);
    let world = model * vec4<f32>(v.position, 1.0);
    var out: VertexOut;
    out.clip = g.view_proj * world;
    out.world = world.xyz;
    out.normal = normal_matrix * v.normal;
    out.color = v.color;
    out.params = v.params;
    return out;
}

fn checker(p: vec2<f32>) -> f32 {
    let cell = floor(p / g.ground.x);
    let odd = (i32(cell.x) + i32(cell.y)) & 1;
    return select(1.0, 0.86, odd == 1);
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let to_eye = normalize(g.eye.xyz - in.world);
    var n = normalize(in.normal);
    if (dot(n, to_eye) < 0.0) {
        n = -n;
    }
    let l = -g.light_dir.xyz;
    var base = in.color.rgb;
    if (in.params.x > 0.5) {
        base = base * checker(in.world.xy);
    }
    let hemi = mix(0.22, 0.42, n.z * 0.5 + 0.5);
    let diffuse = max(dot(n, l), 0.0) * 0.72;
    let h = normalize(l + to_eye);
    let spec = pow(max(dot(n, h), 0.0), 40.0) * in.params.y;
    var rgb = base * (hemi + diffuse) + vec3<f32>(spec);
    if (in.params.x > 0.5) {
        let fade = clamp(length(in.world.xy) / g.ground.z, 0.0, 1.0);
        rgb = mix(rgb, g.background.rgb, fade * fade);
    }
    return vec4<f32>(rgb, 1.0);
}
