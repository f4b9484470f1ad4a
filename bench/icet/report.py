"""Markdown tables from aura-bench-icet's CSV (bench/compare-icet.sh).
    report.py results.csv
Pairs each Aura strategy with the IceT strategy that does the same work:
normal (every rank's whole image to rank 0) with IceT's direct strategy;
binaryswap with IceT's binary swap; directsend with IceT's radix-k, whose
k (ICET_MAGIC_K, 8 by default) is at least the rank count here, so it runs
one round in which every rank receives 1/n of the image from all others,
i.e. direct send; pipeline, which IceT lacks, with IceT's automatic choice.
Aura runs over its own loopback TCP (library aura) and over MPI (aura-mpi,
on the MPI transport of the row's run): Aura/IceT is given for both, the
latter on the same transport. A library "aura-mpi+rle" is Aura with that
SortLast sparse form (aura-bench-icet --sparse): one row per form."""
import collections
import csv
import sys

PAIRS = [('normal', 'direct'), ('binaryswap', 'sequential+bswap'), ('directsend', 'sequential+radixk'),
         ('pipeline', 'sequential+automatic')]


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    rows = list(csv.DictReader(open(sys.argv[1])))
    ms = {}
    diff = {}
    diff_icet = {}
    details = {}
    transports = []
    forms = []
    for r in rows:
        library, _, form = r['library'].partition('+')
        form = form or 'off'
        if library != 'icet' and form not in forms:
            forms.append(form)
        r['library'] = library if library == 'icet' else library + '+' + form
        key = (int(r['ranks']), int(r['width']), r['library'], r['strategy'], r['result'])
        transport = 'tcp-loopback' if library == 'aura' else r['transport']
        if r['library'] == 'icet' and transport not in transports:
            transports.append(transport)
        ms[key + (transport,)] = float(r['median_ms'])
        diff[key + (transport,)] = r['max_diff']
        diff_icet[key] = r['max_diff_icet']
        details[(r['library'], r['strategy'])] = r['detail']
    cases = sorted({(k[0], k[1]) for k in ms})

    for result, title in (('image', 'final image on rank 0'), ('tiles', 'tiles only (no gather to rank 0)')):
        print('#### %s: median ms per frame\n' % title.capitalize())
        head = ['n', 'size', 'Aura strategy', 'sparse', 'Aura ms', 'IceT strategy']
        for t in transports:
            head += ['IceT ms (%s)' % t, 'Aura/IceT (%s)' % t, 'Aura-MPI ms (%s)' % t, 'Aura-MPI/IceT (%s)' % t]
        if result == 'image':
            head += ['max diff from sequential: Aura, IceT', 'max diff Aura-IceT']
        print('| ' + ' | '.join(head) + ' |')
        print('|' + '---|' * len(head))
        for n, size in cases:
            for (aura, icet), form in [(p, f) for p in PAIRS for f in forms]:
                if result == 'tiles' and aura == 'normal':
                    continue  # normal leaves all the blending to rank 0: nothing to time without the gather
                own, mpi = 'aura+' + form, 'aura-mpi+' + form
                a = ms.get((n, size, own, aura, result, 'tcp-loopback'))
                if a is None:
                    continue
                cells = [str(n), '%d²' % size, aura, form, '%.2f' % a, icet]
                for t in transports:
                    i = ms.get((n, size, 'icet', icet, result, t))
                    m = ms.get((n, size, mpi, aura, result, t))
                    cells += ['%.2f' % i, '%.2f' % (a / i)] if i else ['-', '-']
                    cells += ['%.2f' % m, '%.2f' % (m / i)] if i and m else ['-', '-']
                if result == 'image':
                    cells.append('%s, %s' % (diff[(n, size, own, aura, result, 'tcp-loopback')],
                                             diff.get((n, size, 'icet', icet, result, transports[0]), '-')))
                    cells.append(diff_icet[(n, size, own, aura, result)] or '-')
                print('| ' + ' | '.join(cells) + ' |')
        print()

    print('#### Every IceT strategy: median ms per frame, final image on rank 0 / tiles only\n')
    names = [s for s in collections.OrderedDict.fromkeys(r['strategy'] for r in rows if r['library'] == 'icet')]
    head = ['n', 'size', 'transport'] + ['%s (%s)' % (s, details[('icet', s)]) for s in names]
    print('| ' + ' | '.join(head) + ' |')
    print('|' + '---|' * len(head))
    for n, size in cases:
        for t in transports:
            cells = [str(n), '%d²' % size, t]
            for s in names:
                img, til = ms.get((n, size, 'icet', s, 'image', t)), ms.get((n, size, 'icet', s, 'tiles', t))
                cells.append('%s / %s' % ('%.2f' % img if img else '-', '%.2f' % til if til else '-'))
            print('| ' + ' | '.join(cells) + ' |')
    print()


main()
