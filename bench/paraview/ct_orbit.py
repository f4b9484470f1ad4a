"""ParaView's side of bench/compare-paraview.sh: the camera orbit of
apps/aura-volume.cpp over a MetaImage volume, rendered by pvbatch as a
volume, in parallel (mpirun -np K pvbatch) with IceT's sort-last compositing.

    mpirun -np 2 pvbatch --force-offscreen-rendering bench/paraview/ct_orbit.py \
        --volume data/ct-head.mhd --frames 30 --warmup 5 --json out.json --png out.png

How it matches Aura (bench/README.md has the full mapping):
- Geometry. Aura scales the volume into a box whose largest side is 2,
  centred at the origin (voxel i's centre at (i + 0.5) / N of the box, so
  the box spans N * spacing). ParaView keeps physical units with voxel i at
  i * spacing. So ParaView's centre is the centre of its bounds and one Aura
  unit is max(N * spacing) / 2 millimetres; eye = centre + unit * eye_aura.
- Camera. aura-volume's orbit: frame n of T is at azimuth 2 pi n / T about
  the z axis, eye = distance * (cos(el) sin(az), -cos(el) cos(az), sin(el)),
  up +z, vertical field of view 0.6 rad (Camera::SetPerspective).
- Transfer function. The same control points, colour interpolated in RGB,
  opacity piecewise linear, both clamped; Aura's alpha holds for one opacity
  unit, by default the smallest voxel spacing, so ParaView's
  ScalarOpacityUnitDistance is that spacing in millimetres (--opacity-unit).
  Trilinear interpolation, black background, shading off or on (--shade).
- Sampling. ParaView's GPU ray caster adjusts its sample distance itself
  (AutoAdjustSampleDistances, on in ParaView, and pvbatch renders at
  ReductionFactor 1): the smallest voxel spacing in world units
  (vtkOpenGLGPUVolumeRayCastMapper, UpdateSamplingDistance). That is Aura's
  <Renderer sampling="1">, so the two do equal work per ray.
- Data. ParaView's MetaImage reader is serial (rank 0 gets the whole volume,
  the others nothing: no sort-last at all), so the raw file named by the
  .mhd header is read with the raw ImageReader, which ParaView splits into
  one extent per rank; the partition count is checked and printed.

Timing: Render() of each frame on rank 0 (in parallel it returns once the
IceT composite is on rank 0) and glFinish; the median over the frames after
--warmup.
"""

import argparse
import json
import math
import os
import statistics
import sys
import time

from paraview.simple import (CreateRenderView, ImageReader, ProcessIdScalars, Render, SaveScreenshot, Show,
                             GetColorTransferFunction, GetOpacityTransferFunction, _DisableFirstRenderCameraReset)
from paraview import servermanager

# The ct-bone preset of src/core/io/TransferFunctionIO.cpp (docs/transfer-functions.md):
# value (HU), r, g, b, a.
CT_BONE = [
    (-1024, 0.00, 0.00, 0.00, 0.00),
    (200, 0.80, 0.55, 0.40, 0.00),
    (300, 0.90, 0.80, 0.70, 0.15),
    (700, 1.00, 0.95, 0.88, 0.40),
    (1500, 1.00, 1.00, 1.00, 0.50),
]

# MetaImage ElementType -> ImageReader DataScalarType.
SCALAR_TYPES = {
    'MET_CHAR': 'char', 'MET_UCHAR': 'unsigned char', 'MET_SHORT': 'short', 'MET_USHORT': 'unsigned short',
    'MET_INT': 'int', 'MET_UINT': 'unsigned int', 'MET_FLOAT': 'float', 'MET_DOUBLE': 'double',
}


def fail(message):
    sys.stderr.write('ct_orbit.py: error: %s\n' % message)
    sys.exit(1)


def read_mhd(path):
    """The header fields the raw reader needs, from a .mhd with a detached data file."""
    fields = {}
    with open(path) as f:
        for line in f:
            if '=' not in line:
                continue
            key, value = line.split('=', 1)
            fields[key.strip()] = value.strip()
    need = ['NDims', 'DimSize', 'ElementType', 'ElementDataFile']
    missing = [k for k in need if k not in fields]
    if missing:
        fail('%s: missing %s' % (path, ', '.join(missing)))
    if fields['NDims'] != '3':
        fail('%s: NDims = %s, expected 3' % (path, fields['NDims']))
    if fields['ElementType'] not in SCALAR_TYPES:
        fail('%s: ElementType = %s, expected one of %s' % (path, fields['ElementType'], ', '.join(SCALAR_TYPES)))
    if fields.get('CompressedData', 'False') == 'True' or fields['ElementDataFile'] in ('LOCAL', 'LIST'):
        fail('%s: only an uncompressed, detached ElementDataFile is supported' % path)
    if fields.get('HeaderSize', '0') != '0':
        fail('%s: HeaderSize = %s: ParaView\'s raw reader cannot skip a header' % (path, fields['HeaderSize']))
    msb = fields.get('ElementByteOrderMSB', fields.get('BinaryDataByteOrderMSB', 'False')) == 'True'
    return {
        'dims': [int(v) for v in fields['DimSize'].split()],
        'spacing': [float(v) for v in fields.get('ElementSpacing', '1 1 1').split()],
        'type': SCALAR_TYPES[fields['ElementType']],
        'order': 'BigEndian' if msb else 'LittleEndian',
        'file': os.path.join(os.path.dirname(os.path.abspath(path)), fields['ElementDataFile']),
    }


def read_tf(spec):
    """ct-bone, or a file in Aura's transfer-function format (docs/transfer-functions.md), in data units."""
    if spec == 'ct-bone':
        return CT_BONE
    points = []
    with open(spec) as f:
        for number, line in enumerate(f, 1):
            line = line.split('#', 1)[0].strip()
            if not line:
                continue
            if line == 'normalized':
                fail('%s:%d: normalized transfer functions are not supported here' % (spec, number))
            v = line.split()
            if len(v) != 5:
                fail('%s:%d: expected "value r g b a", got "%s"' % (spec, number, line))
            points.append(tuple(float(x) for x in v))
    if not points:
        fail('%s: no control points' % spec)
    return sorted(points, key=lambda p: p[0])


def main():
    p = argparse.ArgumentParser(description='Aura-volume camera orbit in pvbatch (IceT sort-last in parallel).')
    p.add_argument('--volume', required=True, help='a .mhd MetaImage header with a detached raw file')
    p.add_argument('--tf', default='ct-bone', help='ct-bone or an Aura transfer-function file')
    p.add_argument('--frames', type=int, default=30, help='timed frames (after --warmup)')
    p.add_argument('--warmup', type=int, default=5, help='untimed frames first')
    p.add_argument('--size', default='512x512', help='image size WxH')
    p.add_argument('--elevation', type=float, default=15.0, help='degrees (aura-volume default)')
    p.add_argument('--distance', type=float, default=3.6, help='volume radius 1 (aura-volume default)')
    p.add_argument('--fov', type=float, default=0.6, help='vertical field of view, radians (aura-volume)')
    p.add_argument('--opacity-unit', type=float, default=0.0,
                   help="millimetres; 0: the smallest voxel spacing (Aura's default opacity unit)")
    p.add_argument('--shade', action='store_true', help='gradient shading (Aura: <Renderer shading="on">)')
    p.add_argument('--json', help='write the result here')
    p.add_argument('--png', help='write frame 0 (azimuth 0) here')
    args = p.parse_args()
    if args.frames < 1 or args.warmup < 0:
        fail('--frames must be >= 1 and --warmup >= 0')
    width, height = (int(v) for v in args.size.split('x'))

    mhd = read_mhd(args.volume)
    dims, spacing = mhd['dims'], mhd['spacing']
    reader = ImageReader(FileNames=[mhd['file']])
    reader.DataScalarType = mhd['type']
    reader.DataByteOrder = mhd['order']
    reader.FileDimensionality = 3  # one file holds the whole volume (the default 2 reads only its first slice)
    reader.FileLowerLeft = 1  # rows as stored, like Aura's reader
    reader.DataExtent = [0, dims[0] - 1, 0, dims[1] - 1, 0, dims[2] - 1]
    reader.DataSpacing = spacing
    reader.DataOrigin = [0.0, 0.0, 0.0]
    reader.UpdatePipeline()

    ranks = servermanager.ActiveConnection.GetNumberOfDataPartitions()
    ids = ProcessIdScalars(Input=reader)
    ids.UpdatePipeline()
    lo, hi = ids.PointData['ProcessId'].GetRange()
    if int(hi) != ranks - 1:
        fail('the volume is on ranks %d..%d of %d: not distributed' % (lo, hi, ranks))

    view = CreateRenderView()
    view.ViewSize = [width, height]
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.Background = [0.0, 0.0, 0.0]
    display = Show(reader, view)
    display.SetRepresentationType('Volume')
    display.VolumeRenderingMode = 'GPU Based'
    display.InterpolationType = 'Linear'
    display.Shade = 1 if args.shade else 0
    array = reader.PointData.keys()[0]
    display.ColorArrayName = ['POINTS', array]

    tf = read_tf(args.tf)
    colors = GetColorTransferFunction(array)
    colors.AutomaticRescaleRangeMode = 'Never'
    colors.ColorSpace = 'RGB'
    colors.RGBPoints = [c for (v, r, g, b, a) in tf for c in (v, r, g, b)]
    opacity = GetOpacityTransferFunction(array)
    opacity.Points = [c for (v, r, g, b, a) in tf for c in (v, a, 0.5, 0.0)]  # midpoint 0.5, sharpness 0: linear
    display.LookupTable = colors
    display.ScalarOpacityFunction = opacity

    # Aura's units: the box spans N * spacing, its largest side is 2 (see the module comment).
    extent = [n * s for n, s in zip(dims, spacing)]
    unit = max(extent) / 2.0
    centre = [(n - 1) * s / 2.0 for n, s in zip(dims, spacing)]
    display.ScalarOpacityUnitDistance = args.opacity_unit if args.opacity_unit > 0 else min(spacing)

    # The first Render() would reset the camera to fit the data (view angle 30 degrees).
    _DisableFirstRenderCameraReset()
    view.CameraParallelProjection = 0
    el = math.radians(args.elevation)
    total = args.warmup + args.frames

    def place(n):
        az = 2.0 * math.pi * n / total
        eye = (math.cos(el) * math.sin(az), -math.cos(el) * math.cos(az), math.sin(el))
        view.CameraPosition = [c + unit * args.distance * e for c, e in zip(centre, eye)]
        view.CameraFocalPoint = centre
        view.CameraViewUp = [0.0, 0.0, 1.0]
        view.CameraViewAngle = math.degrees(args.fov)

    window = view.GetRenderWindow()  # rank 0's
    times = []
    for n in range(total):
        place(n)
        start = time.perf_counter()
        Render(view)
        window.WaitForCompletion()  # glFinish: llvmpipe may still be drawing when Render() returns (K = 1)
        if n >= args.warmup:
            times.append(time.perf_counter() - start)
    median_ms = 1000.0 * statistics.median(times)

    if args.png:
        place(0)
        SaveScreenshot(args.png, view, ImageResolution=[width, height])
    caps = window.ReportCapabilities().splitlines()
    renderer = ' '.join(l.split(':', 1)[1].strip() for l in caps if l.startswith(('OpenGL renderer', 'OpenGL version')))
    result = {
        'ranks': ranks, 'frames': args.frames, 'warmup': args.warmup, 'size': args.size,
        'median_ms': median_ms, 'fps': 1000.0 / median_ms, 'renderer': renderer,
        'window': window.GetClassName(), 'opacity_unit_mm': display.ScalarOpacityUnitDistance, 'shade': args.shade,
    }
    print('ct_orbit.py: %d ranks, %d frames, median %.2f ms per frame (%s)' % (ranks, args.frames, median_ms, renderer))
    if args.json:
        with open(args.json, 'w') as f:
            json.dump(result, f, indent=1)


main()
