//! The widget's shader (`shader.wgsl`) written directly as naga IR, for the WebGL2 bundle.
//!
//! wgpu's GL backend turns any shader into GLSL through naga. Given WGSL it needs naga's WGSL
//! parser (about 40 KB gzip in the bundle), given SPIR-V its SPIR-V reader (about 20 KB);
//! given the IR itself (`ShaderSource::Naga`) it needs neither. The shader is six
//! expressions long, so it is written out here, and the test at the bottom checks that
//! this IR and the parsed `shader.wgsl` validate and give the same GLSL.

#[cfg(target_arch = "wasm32")]
use wgpu::naga;

use naga::{
    Binding, BuiltIn, EntryPoint, Expression, Function, FunctionArgument, FunctionResult, Interpolation, Literal, Module, Sampling, Scalar, ShaderStage, Span,
    Statement, StructMember, Type, TypeInner, VectorSize,
};

/// A `@location(n)` binding with WGSL's defaults for floats (perspective, centre).
fn location(n: u32) -> Option<Binding> {
    Some(Binding::Location {
        location: n,
        interpolation: Some(Interpolation::Perspective),
        sampling: Some(Sampling::Center),
        blend_src: None,
        per_primitive: false,
    })
}

fn entry(name: &str, stage: ShaderStage, function: Function) -> EntryPoint {
    EntryPoint {
        name: name.into(),
        stage,
        early_depth_test: None,
        workgroup_size: [0; 3],
        workgroup_size_overrides: None,
        function,
        mesh_info: None,
        task_payload: None,
        incoming_ray_payload: None,
    }
}

/// `shader.wgsl` as a module.
pub fn module() -> Module {
    let span = Span::UNDEFINED;
    let mut m = Module::default();
    let vector = |size| Type { name: None, inner: TypeInner::Vector { size, scalar: Scalar::F32 } };
    let vec2 = m.types.insert(vector(VectorSize::Bi), span);
    let vec4 = m.types.insert(vector(VectorSize::Quad), span);
    let members = vec![
        StructMember { name: Some("pos".into()), ty: vec4, binding: Some(Binding::BuiltIn(BuiltIn::Position { invariant: false })), offset: 0 },
        StructMember { name: Some("color".into()), ty: vec4, binding: location(0), offset: 16 },
    ];
    let out = m.types.insert(Type { name: Some("Out".into()), inner: TypeInner::Struct { members, span: 32 } }, span);

    // vs(pos, color) -> Out(vec4(pos, 0.0, 1.0), color)
    let mut vs = Function {
        name: Some("vs".into()),
        arguments: vec![
            FunctionArgument { name: Some("pos".into()), ty: vec2, binding: location(0) },
            FunctionArgument { name: Some("color".into()), ty: vec4, binding: location(1) },
        ],
        result: Some(FunctionResult { ty: out, binding: None }),
        ..Function::default()
    };
    let e = &mut vs.expressions;
    let pos = e.append(Expression::FunctionArgument(0), span);
    let color = e.append(Expression::FunctionArgument(1), span);
    let zero = e.append(Expression::Literal(Literal::F32(0.0)), span);
    let one = e.append(Expression::Literal(Literal::F32(1.0)), span);
    let start = e.len();
    let clip = e.append(Expression::Compose { ty: vec4, components: vec![pos, zero, one] }, span);
    let result = e.append(Expression::Compose { ty: out, components: vec![clip, color] }, span);
    let emitted = e.range_from(start);
    vs.body.push(Statement::Emit(emitted), span);
    vs.body.push(Statement::Return { value: Some(result) }, span);

    // fs(i: Out) -> i.color
    let mut fs = Function {
        name: Some("fs".into()),
        arguments: vec![FunctionArgument { name: Some("i".into()), ty: out, binding: None }],
        result: Some(FunctionResult { ty: vec4, binding: location(0) }),
        ..Function::default()
    };
    let e = &mut fs.expressions;
    let i = e.append(Expression::FunctionArgument(0), span);
    let start = e.len();
    let c = e.append(Expression::AccessIndex { base: i, index: 1 }, span);
    let emitted = e.range_from(start);
    fs.body.push(Statement::Emit(emitted), span);
    fs.body.push(Statement::Return { value: Some(c) }, span);

    m.entry_points.push(entry("vs", ShaderStage::Vertex, vs));
    m.entry_points.push(entry("fs", ShaderStage::Fragment, fs));
    m
}

#[cfg(test)]
mod tests {
    use naga::back::glsl;
    use naga::valid::{Capabilities, ValidationFlags, Validator};

    /// The GLSL ES 3.0 that wgpu's GL backend would get for each entry point.
    fn glsl_of(m: &naga::Module) -> Vec<String> {
        let info = Validator::new(ValidationFlags::all(), Capabilities::empty()).validate(m).expect("the module validates");
        let options = glsl::Options { version: glsl::Version::new_gles(300), ..glsl::Options::default() };
        [("vs", naga::ShaderStage::Vertex), ("fs", naga::ShaderStage::Fragment)]
            .into_iter()
            .map(|(name, stage)| {
                let pipeline = glsl::PipelineOptions { shader_stage: stage, entry_point: name.into(), multiview: None };
                let mut text = String::new();
                let mut w = glsl::Writer::new(&mut text, m, &info, &options, &pipeline, Default::default()).expect("a GLSL writer");
                w.write().expect("GLSL");
                text
            })
            .collect()
    }

    #[test]
    fn the_ir_is_the_wgsl_shader() {
        let parsed = naga::front::wgsl::parse_str(include_str!("shader.wgsl")).expect("shader.wgsl parses");
        let ours = glsl_of(&super::module());
        assert_eq!(ours, glsl_of(&parsed));
        // And it is a shader: the vertex stage writes the position, the fragment stage a colour.
        assert!(ours[0].contains("gl_Position = "), "{}", ours[0]);
        assert!(ours[1].contains("_fs2p_location0 = "), "{}", ours[1]);
    }
}
