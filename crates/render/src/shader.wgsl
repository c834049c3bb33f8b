// The one shader of the renderer: instanced solids with a directional light, and the ground
// with a 10 mm grid so that walking is visible, tinted by height. Instances with colour alpha 0 are ground.

struct Camera {
    view_proj: mat4x4<f32>,
    eye: vec4<f32>,
    light: vec4<f32>,
};

@group(0) @binding(0) var<uniform> camera: Camera;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
};

struct InstanceIn {
    @location(2) m0: vec4<f32>,
    @location(3) m1: vec4<f32>,
    @location(4) m2: vec4<f32>,
    @location(5) m3: vec4<f32>,
    @location(6) colour: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) colour: vec4<f32>,
};

@vertex
fn vs_main(v: VertexIn, i: InstanceIn) -> VertexOut {
    let model = mat4x4<f32>(i.m0, i.m1, i.m2, i.m3);
    let world = model * vec4<f32>(v.position, 1.0);
    var out: VertexOut;
    out.clip = camera.view_proj * world;
    out.world = world.xyz;
    out.normal = (model * vec4<f32>(v.normal, 0.0)).xyz;
    out.colour = i.colour;
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let n = normalize(in.normal);
    let l = normalize(camera.light.xyz);
    let diffuse = abs(dot(n, l));
    var base = in.colour.rgb;
    // Derivatives only in uniform control flow: taken before the branch.
    let w = fwidth(in.world.xy) * 0.8;
    if (in.colour.a < 0.5) {
        // Grid lines every 10 mm, a stronger one every 50 mm.
        let fine = abs(fract(in.world.xy / 10.0 + 0.5) - 0.5) * 10.0;
        let coarse = abs(fract(in.world.xy / 50.0 + 0.5) - 0.5) * 50.0;
        let line_fine = 1.0 - min(smoothstep(vec2<f32>(0.0), w + 0.05, fine).x, smoothstep(vec2<f32>(0.0), w + 0.05, fine).y);
        let line_coarse = 1.0 - min(smoothstep(vec2<f32>(0.0), w + 0.15, coarse).x, smoothstep(vec2<f32>(0.0), w + 0.15, coarse).y);
        base = base * (1.0 - 0.18 * line_fine - 0.25 * line_coarse);
        // Height tint, so that raised and sunken ground are told apart from any side: warm
        // above the plane (an obstacle's top, rough hills), dark blue-grey below it (a hole's
        // floor); full at 3 mm.
        let t = clamp(in.world.z / 3.0, -1.0, 1.0);
        if (t > 0.0) {
            base = mix(base, vec3<f32>(0.86, 0.60, 0.30), t);
        } else {
            base = mix(base, vec3<f32>(0.28, 0.31, 0.40), -t);
        }
        // Walls (box and trench sides) dark, so that their edges are sharp.
        base = base * (1.0 - 0.6 * smoothstep(0.25, 0.7, 1.0 - abs(n.z)));
    }
    return vec4<f32>(base * (0.38 + 0.62 * diffuse), 1.0);
}
