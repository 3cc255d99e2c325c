# Writes src/render/tex_metrics.rs from Computer Modern's TFM files (tftopl, from TeX Live):
# python3 docs/tex_metrics.py, from the repository root.
import re,subprocess,math
def load(name):
    pl=subprocess.run(['tftopl',subprocess.run(['kpsewhich',name+'.tfm'],capture_output=True,text=True).stdout.strip()],capture_output=True,text=True).stdout
    w={}
    for m in re.finditer(r'\(CHARACTER (C (\S)|O (\d+))\s*\n\s*\(CHARWD R ([-\d.]+)\)',pl):
        code=ord(m.group(2)) if m.group(2) else int(m.group(3),8)
        w[code]=float(m.group(4))
    return w
# (em, text, script, scriptscript) font sizes of LaTeX's 10, 11 and 12 pt classes
docs=[(10.0,(10,'10'),(7,'7'),(5,'5')),(10.95,(10.95,'10'),(8,'8'),(6,'6')),(12.0,(12,'12'),(8,'8'),(6,'6'))]
fams={'MI':'cmmi','RM':'cmr','SY':'cmsy','TI':'cmti'}
avail={'cmmi':['5','6','7','8','9','10','12'],'cmr':['5','6','7','8','9','10','12'],'cmsy':['5','6','7','8','9','10'],'cmti':['7','8','9','10','12']}
def font(fam,ds):
    if ds not in avail[fam]:
        # nearest smaller design size LaTeX would substitute
        ds=min(avail[fam],key=lambda d:abs(int(d)-int(ds)))
    return load(fam+ds)
out=['//! Computer Modern\'s glyph widths, for measuring LaTeX math before TeX sets it (written by',
'//! docs/tex_metrics.py from the TFM files; see `measure`): thousandths of an em, the widest of',
'//! LaTeX\'s 10, 11 and 12 point classes, by style (text, script, scriptscript) and character code.','']
for key,fam in fams.items():
    rows=[]
    for st in range(3):
        row=[0]*128
        for doc in docs:
            em=doc[0]; size,ds=doc[1+st]
            w=font(fam,ds)
            for c in range(128):
                if c in w:
                    row[c]=max(row[c],math.ceil(w[c]*size/em*1000))
        rows.append(row)
    out.append(f'pub(super) const {key}: [[u16; 128]; 3] = [')
    for row in rows:
        out.append('    [')
        for i in range(0,128,16):
            out.append('        '+' '.join(f'{v},' for v in row[i:i+16]))
        out.append('    ],')
    out.append('];')
    out.append('')
open('src/render/tex_metrics.rs','w').write('\n'.join(out))
