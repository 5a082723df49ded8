// The one shader of the widget: positions are already in clip space, colours per vertex.
// The WebGPU bundle hands this text to the browser. The WebGL2 bundle carries the same
// shader as naga IR (src/shader_ir.rs), so it needs no shader parser at all; a test checks
// that both give the same GLSL.
struct Out { @builtin(position) pos: vec4<f32>, @location(0) color: vec4<f32> };
@vertex fn vs(@location(0) pos: vec2<f32>, @location(1) color: vec4<f32>) -> Out {
    return Out(vec4<f32>(pos, 0.0, 1.0), color);
}
@fragment fn fs(i: Out) -> @location(0) vec4<f32> { return i.color; }
