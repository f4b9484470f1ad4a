"""Puts two frames side by side with a caption over each, over black, and
prints their mean and largest RGB difference.
    side_by_side.py LEFT.png RIGHT.png OUT.png "left caption" "right caption"
Aura's PNGs hold premultiplied RGBA over a transparent background, so their
RGB is already the image over black; ParaView's screenshots are RGB over its
black background."""
import sys

from PIL import Image, ImageChops, ImageDraw, ImageStat


def main():
    if len(sys.argv) != 6:
        sys.exit(__doc__)
    left, right = (Image.open(p).convert('RGB') for p in sys.argv[1:3])
    if left.size != right.size:
        sys.exit('side_by_side.py: %s is %dx%d, %s is %dx%d' % (sys.argv[1], *left.size, sys.argv[2], *right.size))
    w, h = left.size
    caption = 20
    out = Image.new('RGB', (2 * w, h + caption))
    out.paste(left, (0, caption))
    out.paste(right, (w, caption))
    draw = ImageDraw.Draw(out)
    draw.text((6, 4), sys.argv[4], fill=(255, 255, 255))
    draw.text((w + 6, 4), sys.argv[5], fill=(255, 255, 255))
    out.save(sys.argv[3])
    diff = ImageChops.difference(left, right)
    mean = sum(ImageStat.Stat(diff).mean) / 3
    worst = max(hi for lo, hi in diff.getextrema())
    print('side_by_side.py: %s: RGB difference mean %.1f, max %d (of 255)' % (sys.argv[3], mean, worst))


main()
