// GRAD derived at load (SPEC.md "GRAD", SVOL params[1] = 1), the WebGL2 twin of
// runtime/src/gradient_pass.cpp: one draw per z layer into the gradient texture, reading the
// volume texture as uploaded, with shaders/gradient.frag.glsl.
import { programFor } from './program';

export interface GradientPassInput {
  volume: WebGLTexture;    // R8 or R16 (or R16F), as uploaded for rendering
  gradient: WebGLTexture;  // RGBA8 of the volume's dims; every texel is written
  dims: readonly number[];
  spacing: readonly number[];
  valueScale: number;
  valueBias: number;
}

// Leaves the framebuffer, viewport, program and vertex array bound as they were.
export function deriveGradients(gl: WebGL2RenderingContext, input: GradientPassInput): void {
  const saved = {
    framebuffer: gl.getParameter(gl.DRAW_FRAMEBUFFER_BINDING) as WebGLFramebuffer | null,
    program: gl.getParameter(gl.CURRENT_PROGRAM) as WebGLProgram | null,
    vertexArray: gl.getParameter(gl.VERTEX_ARRAY_BINDING) as WebGLVertexArrayObject | null,
    viewport: gl.getParameter(gl.VIEWPORT) as Int32Array,
  };
  const program = programFor(gl, 'gradient.frag', '').ready();  // cached with the renderer's programs
  const framebuffer = gl.createFramebuffer()!, vertexArray = gl.createVertexArray()!;
  const [X, Y, Z] = input.dims as [number, number, number];
  try {
    gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, framebuffer);
    gl.bindVertexArray(vertexArray);
    gl.useProgram(program.id);
    gl.activeTexture(gl.TEXTURE0);
    gl.bindTexture(gl.TEXTURE_3D, input.volume);
    gl.uniform1i(program.u('u_volume'), 0);
    gl.uniform2f(program.u('u_value_scale_bias'), input.valueScale, input.valueBias);
    gl.uniform3i(program.u('u_volume_size'), X, Y, Z);
    const sp = input.spacing;
    gl.uniform3f(program.u('u_inv_spacing'), 1 / sp[0]!, 1 / sp[1]!, 1 / sp[2]!);
    const layer = program.u('u_layer');
    gl.viewport(0, 0, X, Y);
    gl.disable(gl.BLEND);
    gl.disable(gl.DEPTH_TEST);
    gl.disable(gl.SCISSOR_TEST);
    for (let z = 0; z < Z; ++z) {
      gl.framebufferTextureLayer(gl.DRAW_FRAMEBUFFER, gl.COLOR_ATTACHMENT0, input.gradient, 0, z);
      if (z === 0 && gl.checkFramebufferStatus(gl.DRAW_FRAMEBUFFER) !== gl.FRAMEBUFFER_COMPLETE)
        throw new Error('this browser cannot draw into an RGBA8 3D texture layer, which deriving the gradients needs');
      gl.uniform1i(layer, z);
      gl.drawArrays(gl.TRIANGLES, 0, 3);
    }
  } finally {
    gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, saved.framebuffer);
    gl.bindVertexArray(saved.vertexArray);
    gl.useProgram(saved.program);
    gl.viewport(saved.viewport[0]!, saved.viewport[1]!, saved.viewport[2]!, saved.viewport[3]!);
    gl.deleteFramebuffer(framebuffer);
    gl.deleteVertexArray(vertexArray);
  }
}
