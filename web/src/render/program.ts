// The renderer's shader programs: built once per (stage, #defines) and GL context, checked on
// first use, and one started (with SwiftShader's pipeline warmed) while the pack downloads.
import { shaderSource, type Stage } from './shaders';

export const kUnits = { volume: 0, gradient: 1, labels: 2, tiling: 3, atlas: 4, tf: 5, valueLut: 6, skip: 7, boundary: 8 };
const kSamplers: Record<string, number> = {
  u_volume: kUnits.volume, u_gradient: kUnits.gradient, u_labels: kUnits.labels, u_tiling: kUnits.tiling, u_atlas: kUnits.atlas,
  u_tf: kUnits.tf, u_value_lut: kUnits.valueLut, u_skip: kUnits.skip, u_boundary: kUnits.boundary,
};

// A program whose compile and link have been issued. Browsers compile in another process, so
// nothing waits until `use` first asks for the link status: a program started before the pack
// arrives compiles while it downloads.
export class Program {
  readonly id: WebGLProgram;
  private checked = false;
  private shaders: [WebGLShader, string][];
  private locations = new Map<string, WebGLUniformLocation | null>();
  constructor(private gl: WebGL2RenderingContext, private stage: Stage, defines: string) {
    const compile = (type: number, src: string, name: string): [WebGLShader, string] => {
      const sh = gl.createShader(type)!;
      gl.shaderSource(sh, src);
      gl.compileShader(sh);
      return [sh, name];
    };
    this.shaders = [compile(gl.VERTEX_SHADER, shaderSource('fullscreen.vert', defines), 'fullscreen.vert.glsl'),
      compile(gl.FRAGMENT_SHADER, shaderSource(stage, defines), `${stage}.glsl`)];
    this.id = gl.createProgram()!;
    for (const [sh] of this.shaders) gl.attachShader(this.id, sh);
    gl.linkProgram(this.id);
  }
  // Throws the compile or link log on failure; binds the Objects block once (every stage but the
  // gradient pass, which reads the volume only).
  ready(): this {
    if (this.checked) return this;
    const gl = this.gl;
    if (!gl.getProgramParameter(this.id, gl.LINK_STATUS)) {
      for (const [sh, name] of this.shaders)
        if (!gl.getShaderParameter(sh, gl.COMPILE_STATUS)) throw new Error(`GLSL compile error in ${name}: ${gl.getShaderInfoLog(sh)}`);
      throw new Error(`GLSL link error in ${this.stage}.glsl: ${gl.getProgramInfoLog(this.id)}`);
    }
    for (const [sh] of this.shaders) gl.deleteShader(sh);
    this.shaders = [];
    const block = gl.getUniformBlockIndex(this.id, 'Objects');
    if (block !== gl.INVALID_INDEX) gl.uniformBlockBinding(this.id, block, 0);
    else if (this.stage !== 'gradient.frag') throw new Error('shader lacks the Objects uniform block');
    this.checked = true;
    return this;
  }
  u(name: string): WebGLUniformLocation | null {
    if (!this.locations.has(name)) this.locations.set(name, this.gl.getUniformLocation(this.id, name));
    return this.locations.get(name)!;
  }
}

// The #defines of a pack's programs (renderer.cpp upload): 2D opacity tables, the boundary field,
// and the ray march's speed-ups, all on.
export function programDefines(tf2d: boolean, boundary: boolean): string {
  return `#define LIMNER_TF_2D ${tf2d ? 1 : 0}\n#define LIMNER_BOUNDARY ${boundary ? 1 : 0}\n` +
    '#define LIMNER_ADAPTIVE_STEP 1\n#define LIMNER_JITTER 1\n#define LIMNER_CUBE_CACHE 1\n' +
    '#define LIMNER_REFINE_ENTRY 1\n';
}

const programs = new WeakMap<WebGL2RenderingContext, Map<string, Program>>();
export function programFor(gl: WebGL2RenderingContext, stage: Exclude<Stage, 'fullscreen.vert'>, defines: string): Program {
  let cache = programs.get(gl);
  if (!cache) programs.set(gl, (cache = new Map()));
  const key = `${stage}\n${defines}`;
  let p = cache.get(key);
  if (!p) cache.set(key, (p = new Program(gl, stage, defines)));
  return p;
}

// Starts compiling the program a pack of the usual kind (1D opacity tables, a boundary field)
// needs for `stage`, before the pack arrives. A pack of another kind builds its own on first use.
// A one-pixel draw with no textures bound (they read as zero) makes drivers that compile at the
// first draw (SwiftShader builds its pipeline then) do that now too. It waits, without blocking,
// for the compile (KHR_parallel_shader_compile), and gives up if a pack is drawn first.
export function prebuildProgram(gl: WebGL2RenderingContext, stage: 'slice.frag' | 'volume.frag', skip: () => boolean): void {
  const p = programFor(gl, stage, programDefines(false, true));
  const parallel = gl.getExtension('KHR_parallel_shader_compile') as { COMPLETION_STATUS_KHR: number } | null;
  const poll = () => {
    if (skip()) return;
    if (parallel && !gl.getProgramParameter(p.id, parallel.COMPLETION_STATUS_KHR)) return void setTimeout(poll, 10);
    warmUp(gl, p);
  };
  setTimeout(poll, 0);
}

function warmUp(gl: WebGL2RenderingContext, p: Program): void {
  try {
    p.ready();
  } catch {
    return;  // the real build reports it
  }
  gl.useProgram(p.id);
  Object.entries(kSamplers).forEach(([name, unit]) => gl.uniform1i(p.u(name), unit));
  gl.uniform3f(p.u('u_dims'), 1, 1, 1);
  const ubo = gl.createBuffer();  // an unbound uniform block would make the draw an error
  gl.bindBuffer(gl.UNIFORM_BUFFER, ubo);
  gl.bufferData(gl.UNIFORM_BUFFER, 16384, gl.STATIC_DRAW);
  gl.bindBufferBase(gl.UNIFORM_BUFFER, 0, ubo);
  const vao = gl.createVertexArray();
  gl.bindVertexArray(vao);
  gl.viewport(0, 0, 1, 1);
  gl.drawArrays(gl.TRIANGLES, 0, 3);
  gl.bindVertexArray(null);
  gl.deleteVertexArray(vao);
  gl.deleteBuffer(ubo);
  gl.flush();
  while (gl.getError() !== gl.NO_ERROR);  // a warm-up that failed costs nothing but time
}

