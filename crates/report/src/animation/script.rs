//! The script: the frames as data, and the behaviour that shows them.

use std::fmt::Write as _;

use super::frames::Frames;
use super::view::mm;

/// The `<script>` of the animation whose root element has id `id`: the data `D`, the root,
/// and [`SCRIPT`].
pub(super) fn script(id: &str, frames: &Frames) -> String {
    let mut h = String::new();
    // data: reference then runs, interleaved per frame
    let _ = write!(
        h,
        "<script>(function(){{var D={{n:{n},dt:{dt},t0:{t0},r:[",
        n = frames.count,
        dt = frames.dt,
        t0 = frames.t0
    );
    for (k, [x, y]) in frames.reference.iter().enumerate() {
        let _ = write!(h, "{}{},{}", if k == 0 { "" } else { "," }, mm(*x), mm(*y));
    }
    h.push_str("],p:[");
    for (i, f) in frames.runs.iter().enumerate() {
        h.push_str(if i == 0 { "[" } else { ",[" });
        h.push_str(&run_data(f));
        h.push(']');
    }
    let _ = write!(h, "]}};\nvar root=document.getElementById(\"{id}\");");
    h.push_str(SCRIPT);
    h.push_str("})();</script>\n");
    h
}

/// One run's frames as `x,y,φ` in mm and milliradians, the heading wrapped into (−π, π].
fn run_data(f: &[[f64; 3]]) -> String {
    let mut h = String::new();
    for (k, [x, y, phi]) in f.iter().enumerate() {
        // heading wrapped into (−π, π], milliradians
        let w = phi.sin().atan2(phi.cos());
        let _ = write!(
            h,
            "{}{},{},{}",
            if k == 0 { "" } else { "," },
            mm(*x),
            mm(*y),
            (w * 1000.0).round() as i64
        );
    }
    h
}

/// The animation's behaviour; `D` (data) and `root` are defined before it.
const SCRIPT: &str = "\
var trails=root.querySelectorAll('.trail'),robots=root.querySelectorAll('.robot'),\
refpt=root.querySelector('.refpt'),play=root.querySelector('.play'),\
slider=root.querySelector('.slider'),speed=root.querySelector('.speed'),\
time=root.querySelector('.time'),k=0,timer=null,pts=[];\
for(var i=0;i<D.p.length;i++){var a=D.p[i],s=[];\
for(var j=0;j<D.n;j++){s.push(a[3*j]+','+a[3*j+1]);}pts.push(s);}\
function show(f){k=Math.max(0,Math.min(D.n-1,f));\
for(var i=0;i<D.p.length;i++){var a=D.p[i];\
robots[i].setAttribute('transform','translate('+a[3*k]+','+a[3*k+1]+') rotate('+\
(a[3*k+2]*0.18/Math.PI).toFixed(2)+')');\
trails[i].setAttribute('points',pts[i].slice(0,k+1).join(' '));}\
refpt.setAttribute('cx',D.r[2*k]);refpt.setAttribute('cy',D.r[2*k+1]);\
slider.value=k;time.textContent='t = '+(D.t0+k*D.dt).toFixed(2)+' s';\
root.setAttribute('data-frame',k);}\
function stop(){if(timer!==null){clearInterval(timer);timer=null;}play.textContent='play';}\
function start(){stop();if(k>=D.n-1){show(0);}play.textContent='pause';\
var ms=Math.max(10,1000*D.dt/parseFloat(speed.value));\
timer=setInterval(function(){if(k>=D.n-1){stop();return;}show(k+1);},ms);}\
play.addEventListener('click',function(){if(timer===null){start();}else{stop();}});\
slider.addEventListener('input',function(){stop();show(parseInt(slider.value,10));});\
speed.addEventListener('change',function(){if(timer!==null){start();}});\
show(0);if(/[?&]autoplay\\b/.test(location.search)){start();}";
