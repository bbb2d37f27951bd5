#!/usr/bin/python3
"""VTK 9.1 peers for bench/render: the same volume, image sizes, sample distance, opacity ramp
and shading, rendered by vtkGPUVolumeRayCastMapper (OpenGL; Mesa llvmpipe under Xvfb) and by the
multithreaded CPU vtkFixedPointVolumeRayCastMapper. Prints one line per run:
    peer MAPPER SIZE WALL_SECONDS_PER_FRAME CPU_SECONDS_PER_FRAME
(CPU = process time of all threads, VTK's and llvmpipe's, which is less sensitive to other load)
Run under an X server, e.g.  xvfb-run -a -s "-screen 0 1280x1280x24 -noreset" vtk_peer.py ...
"""
import argparse
import math
import sys
import time

import vtk


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--volume", required=True, help="NIfTI volume (.nii.gz)")
    ap.add_argument("--sizes", default="512,1024")
    ap.add_argument("--frames", type=int, default=5)
    ap.add_argument("--sample-distance", type=float, default=0.5)
    ap.add_argument("--ramp", default="80,255,0.5", help="opacity 0 at LO rising linearly to MAX at HI (raw values)")
    ap.add_argument("--mappers", default="gpu,fixed")
    a = ap.parse_args()
    lo, hi, top = (float(v) for v in a.ramp.split(","))

    reader = vtk.vtkNIFTIImageReader()
    reader.SetFileName(a.volume)
    reader.Update()
    image = reader.GetOutput()

    opacity = vtk.vtkPiecewiseFunction()
    opacity.AddPoint(0, 0.0)
    opacity.AddPoint(lo, 0.0)
    opacity.AddPoint(hi, top)
    colour = vtk.vtkColorTransferFunction()
    colour.AddRGBPoint(0, 0.2, 0.2, 0.2)
    colour.AddRGBPoint(255, 1.0, 0.9, 0.8)
    prop = vtk.vtkVolumeProperty()
    prop.SetScalarOpacity(opacity)
    prop.SetColor(colour)
    prop.SetInterpolationTypeToLinear()
    prop.ShadeOn()
    prop.SetAmbient(0.35)
    prop.SetDiffuse(0.65)
    prop.SetSpecular(0.0)
    prop.SetScalarOpacityUnitDistance(1.0)

    for name in a.mappers.split(","):
        for size in (int(s) for s in a.sizes.split(",")):
            if name == "gpu":
                mapper = vtk.vtkGPUVolumeRayCastMapper()
            else:
                mapper = vtk.vtkFixedPointVolumeRayCastMapper()
            mapper.SetInputData(image)
            mapper.SetAutoAdjustSampleDistances(0)
            mapper.SetSampleDistance(a.sample_distance)
            if name == "fixed":
                mapper.SetInteractiveSampleDistance(a.sample_distance)
                mapper.SetImageSampleDistance(1.0)
            volume = vtk.vtkVolume()
            volume.SetMapper(mapper)
            volume.SetProperty(prop)
            ren = vtk.vtkRenderer()
            ren.SetBackground(0, 0, 0)
            ren.AddVolume(volume)
            win = vtk.vtkRenderWindow()
            win.SetSize(size, size)
            win.AddRenderer(ren)
            cam = ren.GetActiveCamera()
            cx, cy, cz = image.GetCenter()
            yaw, pitch = math.radians(60), math.radians(25)
            cam.SetFocalPoint(cx, cy, cz)
            cam.SetPosition(cx + math.cos(pitch) * math.cos(yaw), cy + math.cos(pitch) * math.sin(yaw), cz + math.sin(pitch))
            cam.SetViewUp(0, 0, 1)
            cam.SetViewAngle(30)
            ren.ResetCamera()
            win.Render()  # warm-up: uploads, shader compilation
            start = time.perf_counter()
            cpu_start = time.process_time()
            for _ in range(a.frames):
                cam.Azimuth(360.0 / a.frames + 1.0)
                ren.ResetCameraClippingRange()
                win.Render()
                if hasattr(win, "WaitForCompletion"):
                    win.WaitForCompletion()
            seconds = (time.perf_counter() - start) / a.frames
            cpu = (time.process_time() - cpu_start) / a.frames
            print(f"peer {name} {size} {seconds:.4f} {cpu:.4f}", flush=True)
            win.Finalize()
            del win, ren, volume, mapper
    return 0


if __name__ == "__main__":
    sys.exit(main())
