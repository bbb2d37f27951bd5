// WebGL2 twin of runtime/src/renderer.cpp: uploads a Scene, keeps the object block and the
// skip grid up to date, and draws a slice or volume frame with one full-screen triangle. The
// uniforms are the runtime's, computed the same way, so both players draw the same pixels.
import * as Gpu from '../pack/contract';
import { mat4, vec3 } from 'gl-matrix';
import { OBLIQUE_TILING, OBLIQUE_TILING_DENOMINATOR, ObjectFlags, lookupAxisScale } from '../pack';
import { buildValueLut, extent, kValueLutSize, withoutVoxels, type Scene } from '../scene';
import { kUnits, programDefines, programFor, type Program } from './program';
import { deriveGradients } from './gradient_pass';
import { computeSkipDistances, type ObjectActivity } from './skip';

export type Vec3 = [number, number, number];

export interface Camera { eye: Vec3; target: Vec3; up: Vec3; fov: number }
export interface Plane { point: Vec3; normal: Vec3 }
export interface Ellipsoid { center: Vec3; radii: Vec3; falloff: number }

export interface ViewState {
  mode: 'slice' | 'volume';
  camera: Camera;
  plane: Plane;
  panX: number; panY: number; zoom: number; rotation: number;  // slice view
  sampleDistance: number;
  light: Vec3; lightViewRelative: boolean;
  background: [number, number, number, number];
  clips: Plane[];            // up to 4; each removes the side its normal points to
  ellipsoid: Ellipsoid | null;
}

export interface ObjectParams {
  visible: boolean; cutaway: boolean; opacity: number; renderScale: number; ambient: number; diffuse: number;
  silhouetteRgb: Vec3; silhouetteStrength: number;
}

const kMaxStepFactor = 2;  // as the runtime: adaptive steps up to twice the sample distance
const rad = (d: number) => (d * Math.PI) / 180;

export function objectDefaults(s: Scene): ObjectParams[] {
  return s.objects.map((o) => ({
    visible: (o.flags & ObjectFlags.visible) !== 0, cutaway: true, opacity: o.opacity, renderScale: o.renderScale,
    ambient: o.ambient, diffuse: o.diffuse, silhouetteRgb: [...o.silhouetteRgb] as Vec3, silhouetteStrength: o.silhouetteStrength,
  }));
}

// Camera on the orbit of limner_set_orbit: yaw about +z from +x, pitch above the xy plane, at
// `distance` times the distance that frames the volume.
export function orbitCamera(s: Scene, yaw: number, pitch: number, distance: number, fov = 30): Camera {
  const e = extent(s);
  const radius = 0.5 * Math.hypot(e[0], e[1], e[2]);
  const d = (radius / Math.sin(rad(fov) * 0.5)) * 1.02 * (distance > 0 ? distance : 1);
  const y = rad(yaw), p = rad(Math.min(Math.max(pitch, -89), 89));
  const c: Vec3 = [e[0] / 2, e[1] / 2, e[2] / 2];
  return { eye: [c[0] + Math.cos(p) * Math.cos(y) * d, c[1] + Math.cos(p) * Math.sin(y) * d, c[2] + Math.sin(p) * d], target: c, up: [0, 0, 1], fov };
}

export function axisPlane(s: Scene, axis: number, position: number): Plane {
  const e = extent(s);
  const point: Vec3 = [e[0] / 2, e[1] / 2, e[2] / 2];
  const normal: Vec3 = [0, 0, 0];
  point[axis] = Math.min(Math.max(position, 0), 1) * e[axis];
  normal[axis] = 1;
  return { point, normal };
}

export function defaultView(s: Scene): ViewState {
  return {
    mode: 'volume', camera: orbitCamera(s, 60, 25, 1), plane: axisPlane(s, 2, 0.5), panX: 0, panY: 0, zoom: 1, rotation: 0,
    sampleDistance: 0.5, light: [-0.4, 0.6, 1], lightViewRelative: true, background: [0, 0, 0, 1], clips: [], ellipsoid: null,
  };
}

export class Renderer {
  view: ViewState;
  params: ObjectParams[];
  textureBytes = 0;
  private objectsDirty = true;
  private skipDirty = true;
  private activity: ObjectActivity[] = [];
  private valueLut: Uint8Array;
  private minValue = 0;
  private valueScale = 1;
  private valueBias = 0;
  private defines: string;
  private tex: Record<keyof typeof kUnits, WebGLTexture>;
  private ubo: WebGLBuffer;
  private vao: WebGLVertexArrayObject;
  private readonly tf2d: boolean;
  private readonly hasBoundary: boolean;
  private readonly hasLabels: boolean;
  private gradientsPending = false;  // SVOL says derived, and no volume frame has needed them yet
  readonly scene: Scene;  // geometry, objects and tables; the voxel arrays live on the GPU only

  constructor(private gl: WebGL2RenderingContext, scene: Scene) {
    this.scene = scene;
    this.hasLabels = scene.labels !== null;
    this.view = defaultView(scene);
    this.params = objectDefaults(scene);
    this.tf2d = scene.tf.gradientBins > 1;
    this.hasBoundary = scene.boundary !== null;
    this.valueLut = buildValueLut(scene, this.params.map((p) => p.visible));
    this.tex = this.upload();
    this.scene = withoutVoxels(scene);
    this.ubo = gl.createBuffer()!;
    gl.bindBuffer(gl.UNIFORM_BUFFER, this.ubo);
    gl.bufferData(gl.UNIFORM_BUFFER, 16384, gl.DYNAMIC_DRAW);
    this.textureBytes += 16384;
    this.vao = gl.createVertexArray()!;
    this.defines = programDefines(this.tf2d, this.hasBoundary);
    const err = gl.getError();
    if (err === gl.OUT_OF_MEMORY)
      throw new Error(`out of GPU memory uploading the pack (${this.textureBytes} bytes of textures); bake a smaller level with \`limner-bake bake RECIPE --max-dim N\``);
    if (err !== gl.NO_ERROR) throw new Error(`WebGL error 0x${err.toString(16)} during texture upload`);
  }

  markObjectsDirty(): void { this.objectsDirty = true; }

  // The gradient texture, derived from the volume texture before the first volume frame.
  private ensureGradients(): void {
    if (!this.gradientsPending) return;
    const gl = this.gl, s = this.scene;
    gl.deleteTexture(this.tex.gradient);
    this.tex.gradient = this.texture3d(gl.RGBA8, gl.RGBA, gl.UNSIGNED_BYTE, s.dims, null, true);
    deriveGradients(gl, { volume: this.tex.volume, gradient: this.tex.gradient, dims: s.dims, spacing: s.spacing,
      valueScale: this.valueScale, valueBias: this.valueBias });  // throws: still pending, reported again
    this.textureBytes += s.dims[0] * s.dims[1] * s.dims[2] * 4;
    this.gradientsPending = false;
  }

  // Frees the pack's textures and buffers (another pack replaces this one; programs are kept).
  dispose(): void {
    const gl = this.gl;
    for (const t of Object.values(this.tex)) gl.deleteTexture(t);
    gl.deleteBuffer(this.ubo);
    gl.deleteVertexArray(this.vao);
    this.textureBytes = 0;
  }

  private texture3d(internal: number, format: number, type: number, dims: readonly number[], data: ArrayBufferView | null, linear: boolean): WebGLTexture {
    const gl = this.gl;
    const t = gl.createTexture()!;
    gl.bindTexture(gl.TEXTURE_3D, t);
    const filter = linear ? gl.LINEAR : gl.NEAREST;
    gl.texParameteri(gl.TEXTURE_3D, gl.TEXTURE_MIN_FILTER, filter);
    gl.texParameteri(gl.TEXTURE_3D, gl.TEXTURE_MAG_FILTER, filter);
    for (const w of [gl.TEXTURE_WRAP_S, gl.TEXTURE_WRAP_T, gl.TEXTURE_WRAP_R]) gl.texParameteri(gl.TEXTURE_3D, w, gl.CLAMP_TO_EDGE);
    gl.texImage3D(gl.TEXTURE_3D, 0, internal, dims[0], dims[1], dims[2], 0, format, type, data);
    return t;
  }

  private upload(): Record<keyof typeof kUnits, WebGLTexture> {
    const gl = this.gl, s = this.scene;
    const max3d = gl.getParameter(gl.MAX_3D_TEXTURE_SIZE) as number;
    const fits = (d: readonly number[]) => d.every((x) => x <= max3d);
    if (!fits(s.dims) || (s.atlas && (!fits(s.atlas.dims) || !fits(s.tiling!.dims))))
      throw new Error(`the volume ${s.dims.join('x')} (or its tiling or atlas) exceeds this browser's MAX_3D_TEXTURE_SIZE ${max3d}; ` +
        `bake a smaller level with \`limner-bake bake RECIPE --max-dim ${max3d}\``);
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
    const voxels = s.dims[0] * s.dims[1] * s.dims[2];
    const one = [1, 1, 1], zero = new Uint8Array(4);
    const range = s.valueMax - s.valueMin;
    let volume: WebGLTexture;
    if (s.volume8) {
      volume = this.texture3d(gl.R8, gl.RED, gl.UNSIGNED_BYTE, s.dims, s.volume8, true);
      this.valueScale = 255 / range;
      this.valueBias = (s.valueOffset - s.valueMin) / range;
      this.textureBytes += voxels;
    } else {
      // ES has no normalised R16: EXT_texture_norm16 where the browser has it, else R16F of
      // value / 65535 (11 significant bits: 1/2048 of the range at worst, below one 8-bit step).
      const norm16 = gl.getExtension('EXT_texture_norm16') as { R16_EXT: number } | null;
      const v16 = s.volume16!;
      if (norm16) {
        volume = this.texture3d(norm16.R16_EXT, gl.RED, gl.UNSIGNED_SHORT, s.dims, v16, true);
      } else {
        const f = new Float32Array(v16.length);
        for (let i = 0; i < v16.length; ++i) f[i] = v16[i] / 65535;
        volume = this.texture3d(gl.R16F, gl.RED, gl.FLOAT, s.dims, f, true);
      }
      this.valueScale = s.volume16Normalised ? 1 : 65535 / range;
      this.valueBias = s.volume16Normalised ? 0 : (s.valueOffset - s.valueMin) / range;
      this.textureBytes += voxels * 2;
    }
    // Derived gradients wait for the first volume frame (ensureGradients): slices compute theirs.
    this.gradientsPending = s.gradients === null;
    const gradient = this.gradientsPending
      ? this.texture3d(gl.RGBA8, gl.RGBA, gl.UNSIGNED_BYTE, one, zero, true)
      : this.texture3d(gl.RGBA8, gl.RGBA, gl.UNSIGNED_BYTE, s.dims, s.gradients, true);
    if (!this.gradientsPending) this.textureBytes += voxels * 4;
    const boundary = this.hasBoundary
      ? this.texture3d(gl.RG8UI, gl.RG_INTEGER, gl.UNSIGNED_BYTE, s.dims, s.boundary, false)
      : this.texture3d(gl.RG8UI, gl.RG_INTEGER, gl.UNSIGNED_BYTE, one, zero, false);
    if (this.hasBoundary) this.textureBytes += voxels * 2;
    const useLabels = s.labels !== null && !this.hasBoundary;  // the boundary field's byte 0 is the labels
    const labels = useLabels
      ? this.texture3d(gl.R8UI, gl.RED_INTEGER, gl.UNSIGNED_BYTE, s.dims, s.labels, false)
      : this.texture3d(gl.R8UI, gl.RED_INTEGER, gl.UNSIGNED_BYTE, one, zero, false);
    if (useLabels) this.textureBytes += voxels;
    let tiling: WebGLTexture, atlas: WebGLTexture;
    if (s.tiling && s.atlas) {
      const t = s.tiling;
      if (t.colours ** 4 <= 256) {
        tiling = this.texture3d(gl.R8UI, gl.RED_INTEGER, gl.UNSIGNED_BYTE, t.dims, Uint8Array.from(t.cubes), false);
        this.textureBytes += t.cubes.length;
      } else {
        tiling = this.texture3d(gl.R16UI, gl.RED_INTEGER, gl.UNSIGNED_SHORT, t.dims, t.cubes, false);
        this.textureBytes += t.cubes.length * 2;
      }
      atlas = this.texture3d(gl.RGBA8, gl.RGBA, gl.UNSIGNED_BYTE, s.atlas.dims, s.atlas.data, true);
      this.textureBytes += s.atlas.data.length;
    } else {
      tiling = this.texture3d(gl.R8UI, gl.RED_INTEGER, gl.UNSIGNED_BYTE, one, zero, false);
      atlas = this.texture3d(gl.RGBA8, gl.RGBA, gl.UNSIGNED_BYTE, one, zero, true);
    }
    // Opacity tables as R16F, filterable in WebGL2; 1D tables as a 2D texture (entries x tables).
    const tf = s.tf;
    let tfTex: WebGLTexture;
    if (this.tf2d) {
      tfTex = this.texture3d(gl.R16F, gl.RED, gl.FLOAT, [tf.entries, tf.gradientBins, tf.tables], tf.values, true);
    } else {
      tfTex = gl.createTexture()!;
      gl.bindTexture(gl.TEXTURE_2D, tfTex);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.LINEAR);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
      gl.texImage2D(gl.TEXTURE_2D, 0, gl.R16F, tf.entries, tf.tables, 0, gl.RED, gl.FLOAT, tf.values);
    }
    this.textureBytes += tf.values.length * 2;
    const valueLut = gl.createTexture()!;
    gl.bindTexture(gl.TEXTURE_2D, valueLut);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.R8UI, kValueLutSize, 1, 0, gl.RED_INTEGER, gl.UNSIGNED_BYTE, this.valueLut);
    this.textureBytes += kValueLutSize;
    const skip = this.texture3d(gl.R8UI, gl.RED_INTEGER, gl.UNSIGNED_BYTE, s.bricks.dims, null, false);
    this.textureBytes += s.bricks.dims[0] * s.bricks.dims[1] * s.bricks.dims[2];
    return { volume, gradient, labels, tiling, atlas, tf: tfTex, valueLut, skip, boundary };
  }

  // SPEC.md "Texture lookup": q = R A (p - X/2) / r + T/2 for an oblique tiling, else A p / r; the
  // shader takes R A as one matrix.
  private bindTilingPlacement(p: Program, s: Scene): void {
    const gl = this.gl, t = s.tiling;
    const a = lookupAxisScale(!!t && t.metric, s.spacing);
    const turn = new Float32Array([a[0], 0, 0, 0, a[1], 0, 0, 0, a[2]]);
    let pivot = [0, 0, 0], centre = [0, 0, 0];
    if (t && t.oblique) {
      for (let row = 0; row < 3; ++row)
        for (let col = 0; col < 3; ++col) turn[col * 3 + row] = OBLIQUE_TILING[row]![col]! / OBLIQUE_TILING_DENOMINATOR * a[col]; // column-major
      pivot = s.dims.map((d) => 0.5 * d);
      centre = t.dims.map((d) => 0.5 * d);
    }
    gl.uniformMatrix3fv(p.u('u_tiling_turn'), false, turn);
    gl.uniform3f(p.u('u_tiling_pivot'), pivot[0]!, pivot[1]!, pivot[2]!);
    gl.uniform3f(p.u('u_tiling_centre'), centre[0]!, centre[1]!, centre[2]!);
  }

  private program(stage: 'slice.frag' | 'volume.frag'): Program {
    return programFor(this.gl, stage, this.defines).ready();  // built on first use: a slice never waits for the volume shader
  }

  private updateObjects(): void {
    const gl = this.gl, s = this.scene;
    const block = new ArrayBuffer(Gpu.kGpuObjectSlots * Gpu.GpuObject.size);  // the std140 "Objects" block
    const f = new Float32Array(block), i32 = new Int32Array(block);
    const activity: ObjectActivity[] = [];
    s.objects.forEach((o, i) => {
      const p = this.params[i];
      const scale = Number.isFinite(p.renderScale) && p.renderScale > 0 ? p.renderScale : 1;
      const opacity = Number.isFinite(p.opacity) ? Math.max(p.opacity, 0) : 0;
      const b = (i * Gpu.GpuObject.size) / 4;  // the record, in 4-byte words
      f.set([...p.silhouetteRgb, Math.min(Math.max(p.silhouetteStrength, 0), 1)], b + Gpu.GpuObject.silhouette / 4);
      f.set([p.ambient, p.diffuse, opacity, scale], b + Gpu.GpuObject.shading / 4);
      f.set([1 / scale, (o.opacityTf + 0.5) / s.tf.tables, o.cubeSize, 0], b + Gpu.GpuObject.extra / 4);
      const cubes = (o.flags & ObjectFlags.hasCubes) !== 0 && s.atlas !== null;
      const flags = (p.visible ? Gpu.kGpuVisible : 0) | (cubes ? Gpu.kGpuHasCubes : 0) | (p.cutaway ? Gpu.kGpuCutaway : 0);
      i32.set([flags, o.atlasSet, o.cubeSize, o.opacityTf], b + Gpu.GpuObject.info / 4);
      activity.push({ active: p.visible && opacity > 0, table: o.opacityTf });
    });
    gl.bindBuffer(gl.UNIFORM_BUFFER, this.ubo);
    gl.bufferSubData(gl.UNIFORM_BUFFER, 0, block);
    if (s.hasValueObjects) {  // hidden value-range objects hand their values to the next one
      this.valueLut = buildValueLut(s, this.params.map((p) => p.visible));
      gl.bindTexture(gl.TEXTURE_2D, this.tex.valueLut);
      gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
      gl.texSubImage2D(gl.TEXTURE_2D, 0, 0, 0, kValueLutSize, 1, gl.RED_INTEGER, gl.UNSIGNED_BYTE, this.valueLut);
    }
    // The lowest normalised value any shown object can be opaque at (renderer.cpp update_objects).
    const { entries: N, gradientBins: G, values: tf } = s.tf;
    const range = s.valueMax - s.valueMin;
    let minValue = 1;
    s.objects.forEach((o, i) => {
      if (!activity[i].active) return;
      let lowest = 0;
      if (o.flags & ObjectFlags.byValueRange) lowest = Math.min(Math.max((o.valueMin - s.valueMin) / range, 0), 1);
      for (let n = 0; n < N; ++n) {
        let any = false;
        for (let g = 0; g < G && !any; ++g) any = tf[(o.opacityTf * G + g) * N + n] > 0;
        if (any) {
          lowest = Math.max(lowest, n > 0 ? (n - 1) / (N - 1) : 0);
          break;
        }
        if (n + 1 === N) lowest = 1;
      }
      minValue = Math.min(minValue, lowest);
    });
    this.minValue = Math.max(0, minValue - 1 / 512);
    this.activity = activity;
    this.skipDirty = true;
    this.objectsDirty = false;
  }

  private updateSkipGrid(): void {
    const gl = this.gl, d = this.scene.bricks.dims;
    const skip = computeSkipDistances(this.scene, this.valueLut, this.activity);
    gl.bindTexture(gl.TEXTURE_3D, this.tex.skip);
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
    gl.texSubImage3D(gl.TEXTURE_3D, 0, 0, 0, 0, d[0], d[1], d[2], gl.RED_INTEGER, gl.UNSIGNED_BYTE, skip);
    this.skipDirty = false;
  }

  private bindCommon(p: Program, light: vec3): void {
    const gl = this.gl, s = this.scene;
    gl.useProgram(p.id);
    const bind = (unit: number, target: number, t: WebGLTexture, name: string) => {
      gl.activeTexture(gl.TEXTURE0 + unit);
      gl.bindTexture(target, t);
      gl.uniform1i(p.u(name), unit);
    };
    bind(kUnits.volume, gl.TEXTURE_3D, this.tex.volume, 'u_volume');
    bind(kUnits.gradient, gl.TEXTURE_3D, this.tex.gradient, 'u_gradient');
    bind(kUnits.labels, gl.TEXTURE_3D, this.tex.labels, 'u_labels');
    bind(kUnits.tiling, gl.TEXTURE_3D, this.tex.tiling, 'u_tiling');
    bind(kUnits.atlas, gl.TEXTURE_3D, this.tex.atlas, 'u_atlas');
    bind(kUnits.tf, this.tf2d ? gl.TEXTURE_3D : gl.TEXTURE_2D, this.tex.tf, 'u_tf');
    bind(kUnits.valueLut, gl.TEXTURE_2D, this.tex.valueLut, 'u_value_lut');
    bind(kUnits.boundary, gl.TEXTURE_3D, this.tex.boundary, 'u_boundary');
    bind(kUnits.skip, gl.TEXTURE_3D, this.tex.skip, 'u_skip');
    gl.bindBufferBase(gl.UNIFORM_BUFFER, 0, this.ubo);

    gl.uniform3f(p.u('u_dims'), s.dims[0], s.dims[1], s.dims[2]);
    gl.uniform3f(p.u('u_inv_dims'), 1 / s.dims[0], 1 / s.dims[1], 1 / s.dims[2]);
    gl.uniform3f(p.u('u_spacing'), s.spacing[0], s.spacing[1], s.spacing[2]);
    gl.uniform2f(p.u('u_value_scale_bias'), this.valueScale, this.valueBias);
    gl.uniform1i(p.u('u_has_labels'), this.hasLabels ? 1 : 0);
    gl.uniform1i(p.u('u_has_value_objects'), s.hasValueObjects ? 1 : 0);
    const t = s.tiling, a = s.atlas;
    gl.uniform3i(p.u('u_tiling_dims'), t ? t.dims[0] : 1, t ? t.dims[1] : 1, t ? t.dims[2] : 1);
    this.bindTilingPlacement(p, s);
    if (a) gl.uniform3f(p.u('u_inv_atlas_dims'), 1 / a.dims[0], 1 / a.dims[1], 1 / a.dims[2]);
    else gl.uniform3f(p.u('u_inv_atlas_dims'), 1, 1, 1);
    gl.uniform1f(p.u('u_slot_size'), a ? a.slotSize : 0);
    gl.uniform1f(p.u('u_atlas_gutter'), a ? a.gutter : 0);
    gl.uniform1i(p.u('u_cube_clamp'), !a || a.gutter === 0 ? 1 : 0);
    gl.uniform1i(p.u('u_layers_per_set'), a ? a.layersPerSet : 0);
    const N = s.tf.entries, G = s.tf.gradientBins;
    gl.uniform2f(p.u('u_tf_scale_bias'), (N - 1) / N, 0.5 / N);
    if (G > 1) gl.uniform2f(p.u('u_grad_scale_bias'), (G - 1) / G, 0.5 / G);
    else gl.uniform2f(p.u('u_grad_scale_bias'), 0, 0.5);
    const l = vec3.normalize(vec3.create(), light);
    gl.uniform3f(p.u('u_light'), l[0], l[1], l[2]);
    gl.uniform4fv(p.u('u_background'), this.view.background);
  }

  // Draws one frame into the current framebuffer at width x height pixels.
  render(width: number, height: number): void {
    const gl = this.gl, v = this.view, s = this.scene;
    const p = this.program(v.mode === 'slice' ? 'slice.frag' : 'volume.frag');
    if (this.objectsDirty) this.updateObjects();
    if (this.skipDirty && v.mode === 'volume') this.updateSkipGrid();
    if (v.mode === 'volume') this.ensureGradients();
    gl.viewport(0, 0, width, height);
    gl.disable(gl.DEPTH_TEST);
    gl.disable(gl.BLEND);
    gl.disable(gl.CULL_FACE);
    gl.disable(gl.SCISSOR_TEST);
    gl.bindVertexArray(this.vao);
    const aspect = width / height;
    const ext = extent(s);
    const center = vec3.fromValues(ext[0] / 2, ext[1] / 2, ext[2] / 2);
    if (v.mode === 'slice') {
      const n = vec3.normalize(vec3.create(), v.plane.normal);
      const hint = Math.abs(n[2]) > 0.9 ? vec3.fromValues(0, 1, 0) : vec3.fromValues(0, 0, 1);
      const u0 = vec3.normalize(vec3.create(), vec3.cross(vec3.create(), hint, n));
      const v0 = vec3.cross(vec3.create(), n, u0);
      const r = rad(v.rotation);
      const u = vec3.scaleAndAdd(vec3.create(), vec3.scale(vec3.create(), u0, Math.cos(r)), v0, Math.sin(r));
      const w = vec3.scaleAndAdd(vec3.create(), vec3.scale(vec3.create(), v0, Math.cos(r)), u0, -Math.sin(r));
      const c = vec3.scaleAndAdd(vec3.create(), center, n, -vec3.dot(vec3.sub(vec3.create(), center, v.plane.point), n));
      vec3.scaleAndAdd(c, c, u, v.panX);
      vec3.scaleAndAdd(c, c, w, v.panY);
      const base = (0.5 * Math.max(...ext)) / Math.max(v.zoom, 1e-3);
      const halfU = aspect >= 1 ? base * aspect : base, halfV = aspect >= 1 ? base : base / aspect;
      const l = v.lightViewRelative
        ? vec3.fromValues(u[0] * v.light[0] + w[0] * v.light[1] + n[0] * v.light[2], u[1] * v.light[0] + w[1] * v.light[1] + n[1] * v.light[2],
          u[2] * v.light[0] + w[2] * v.light[1] + n[2] * v.light[2])
        : vec3.fromValues(...v.light);
      this.bindCommon(p, l);
      gl.uniform3f(p.u('u_plane_center'), c[0], c[1], c[2]);
      gl.uniform3f(p.u('u_plane_u'), u[0] * halfU, u[1] * halfU, u[2] * halfU);
      gl.uniform3f(p.u('u_plane_v'), w[0] * halfV, w[1] * halfV, w[2] * halfV);
      gl.uniform1i(p.u('u_object_ids'), 0);
    } else {
      this.bindVolume(p, aspect, center);
    }
    gl.drawArrays(gl.TRIANGLES, 0, 3);
    gl.bindVertexArray(null);
  }

  private bindVolume(p: Program, aspect: number, center: vec3): void {
    const gl = this.gl, v = this.view, s = this.scene;
    const ext = extent(s);
    const eye = vec3.fromValues(...v.camera.eye), target = vec3.fromValues(...v.camera.target);
    let up = vec3.fromValues(...v.camera.up);
    if (vec3.length(up) < 1e-6) up = vec3.fromValues(0, 0, 1);
    const f = vec3.normalize(vec3.create(), vec3.sub(vec3.create(), target, eye));
    if (vec3.length(vec3.cross(vec3.create(), f, up)) < 1e-6) up = Math.abs(f[2]) < 0.9 ? vec3.fromValues(0, 0, 1) : vec3.fromValues(0, 1, 0);
    const fov = v.camera.fov > 0 ? Math.min(Math.max(v.camera.fov, 1), 170) : 30;
    const radius = 0.5 * Math.hypot(ext[0], ext[1], ext[2]);
    const distance = vec3.distance(center, eye);
    const near = Math.max(distance - 1.5 * radius, 0.01 * radius), far = distance + 1.5 * radius;
    const viewM = mat4.lookAt(mat4.create(), eye, target, up);
    const proj = mat4.perspective(mat4.create(), rad(fov), aspect, near, far);
    const inv = mat4.invert(mat4.create(), mat4.multiply(mat4.create(), proj, viewM))!;
    // Rows of the view matrix: the camera's right, up and back axes in world space.
    const row = (r: number) => [viewM[r], viewM[4 + r], viewM[8 + r]];
    const [right, camUp, back] = [row(0), row(1), row(2)];
    const L = v.light;
    const light = v.lightViewRelative
      ? vec3.fromValues(right[0] * L[0] + camUp[0] * L[1] + back[0] * L[2], right[1] * L[0] + camUp[1] * L[1] + back[1] * L[2],
        right[2] * L[0] + camUp[2] * L[1] + back[2] * L[2])
      : vec3.fromValues(...L);
    this.bindCommon(p, light);
    const b = s.bricks;
    gl.uniformMatrix4fv(p.u('u_inv_view_proj'), false, inv);
    gl.uniform1f(p.u('u_step'), v.sampleDistance);
    gl.uniform1f(p.u('u_max_step'), v.sampleDistance * kMaxStepFactor);
    gl.uniform3i(p.u('u_brick_dims'), b.dims[0], b.dims[1], b.dims[2]);
    gl.uniform1f(p.u('u_brick'), b.brick);
    gl.uniform1f(p.u('u_inv_brick'), 1 / b.brick);
    gl.uniform1i(p.u('u_skipping'), 1);
    gl.uniform1f(p.u('u_termination'), 0.95);
    gl.uniform1f(p.u('u_min_value'), this.minValue);
    const planes = new Float32Array(16);
    const clips = v.clips.slice(0, 4);
    clips.forEach((c, i) => {
      const n = vec3.normalize(vec3.create(), c.normal);
      planes.set([n[0] * s.spacing[0], n[1] * s.spacing[1], n[2] * s.spacing[2], -vec3.dot(n, c.point)], i * 4);
    });
    gl.uniform4fv(p.u('u_clip'), planes);
    gl.uniform1i(p.u('u_clip_count'), clips.length);
    const e = v.ellipsoid ?? { center: [0, 0, 0], radii: [1, 1, 1], falloff: 0.2 };
    gl.uniform3f(p.u('u_ellipsoid_scale'), s.spacing[0] / e.radii[0], s.spacing[1] / e.radii[1], s.spacing[2] / e.radii[2]);
    gl.uniform3f(p.u('u_ellipsoid_offset'), e.center[0] / e.radii[0], e.center[1] / e.radii[1], e.center[2] / e.radii[2]);
    gl.uniform1f(p.u('u_ellipsoid_falloff'), Math.max(e.falloff, 1e-4));
    gl.uniform1i(p.u('u_ellipsoid'), v.ellipsoid ? 1 : 0);
  }
}
