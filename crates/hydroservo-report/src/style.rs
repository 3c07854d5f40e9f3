//! The pages' stylesheet: one column that fits any width, tables that fit
//! their box (the claims table becomes one card per row on a phone) or
//! scroll inside it instead of widening the page, and a print sheet: A4
//! with page numbers, the SVG figures, repeated table headers, unbroken
//! rows and figures no taller than half a page.

/// The whole stylesheet, inlined into `report.html`.
pub const STYLE: &str = r#"
*,*::before,*::after{box-sizing:border-box}
html{-webkit-text-size-adjust:100%;text-size-adjust:100%}
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,"DejaVu Sans",sans-serif;line-height:1.5;
 max-width:1100px;margin:0 auto;padding:1rem;color:#1d1d1d;background:#fff;overflow-wrap:break-word}
h1{font-size:1.6rem;line-height:1.25}h2{font-size:1.3rem;margin-top:2.2rem;border-bottom:1px solid #ddd}
h3{font-size:1.1rem;margin-top:1.6rem}
a{color:#0b5cab}
nav ol{columns:2 14rem;padding-left:1.2rem}
.scroll{overflow-x:auto;-webkit-overflow-scrolling:touch;max-width:100%;margin:1rem 0}
table{border-collapse:collapse;font-size:.92rem}
table.wide{min-width:56rem}
table.claims{width:100%}
table.claims td small{display:inline-block;white-space:normal;min-width:7rem;text-align:left}
td.quote{min-width:12rem}
th,td{border:1px solid #ccc;padding:.3rem .5rem;text-align:left;vertical-align:top}
thead th{background:#f1f3f5}
td.n{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}
.nowrap{white-space:nowrap}
.pass{color:#17662c;font-weight:bold}.fail{color:#b00020;font-weight:bold}
.thin{background:#fff4d6}.flag{color:#8a5a00;font-weight:bold;white-space:nowrap}
.amber{background:#ffe8c2;color:#7a4a00}
td.pass,td.thin,td.amber,td.fail{font-weight:bold}
td.pass{background:#e3f4e8}td.fail{background:#fde2e6}
#verdict{margin:.4rem 0 1rem}#verdict .scroll{margin:.3rem 0}
.verdict-head{margin:.2rem 0}
table.verdict{font-size:.85rem;width:100%;max-width:34rem}
table.verdict th,table.verdict td{padding:.12rem .4rem;white-space:nowrap}
p.top{margin:1.6rem 0 0;font-size:.85rem;text-align:right}
p.top+h2{margin-top:.2rem}
h2.toc{font-size:1.1rem;border:0;margin:1rem 0 .2rem}
nav ol ol{columns:auto;padding-left:1rem;font-size:.92rem}
img.print{display:none}
details.chart{margin:1rem 0;border:1px solid #ddd;padding:.4rem .6rem}
details.chart summary{cursor:pointer;color:#0b5cab}
.chart-buttons{margin:.4rem 0}.chart-buttons button{margin-right:.4rem;font:inherit;font-size:.85rem}
.chart-box{width:100%;overflow:hidden}
li.error{color:#b00020}
li.warning{color:#8a5a00}
p.ok{color:#17662c}
figure{margin:1.2rem 0}
figure img{display:block;max-width:100%;height:auto;border:1px solid #ddd}
svg{display:block;max-width:100%;height:auto}
figcaption{color:#444;font-size:.92rem}
.pair{display:grid;grid-template-columns:1fr 1fr;gap:1rem}
.pair>div{min-width:0;border-left:4px solid #ddd;padding-left:.8rem}
.pair>div.paper{border-color:#e69f00}.pair>div.ours{border-color:#0072b2}
blockquote{margin:.4rem 0;font-style:italic}
code{background:#f1f3f5;padding:0 .2em;overflow-wrap:anywhere}
.note{color:#444;font-size:.92rem}
@media (max-width:700px){
 body{padding:.6rem}
 h1{font-size:1.3rem}
 .pair{grid-template-columns:1fr}
 table{font-size:.85rem}
 table.claims,table.claims tbody,table.claims tr,table.claims td{display:block;width:100%}
 table.claims thead{display:none}
 table.claims tr{border:1px solid #ccc;margin:0 0 .6rem;padding:.2rem 0}
 table.claims td{border:0;padding:.1rem .5rem;text-align:left;white-space:normal}
 table.claims td[data-label]:not([data-label=""])::before{content:attr(data-label) ": ";font-weight:normal;color:#555}
 td.quote{min-width:0}
}
@media print{
 @page{size:A4;margin:15mm 15mm 18mm;@bottom-center{content:counter(page) " / " counter(pages);font-size:9pt;color:#555}}
 body{max-width:none;padding:0;font-size:10pt}
 nav,p.top,details.chart,picture.screen{display:none}
 img.print{display:block;width:100%;height:auto}
 figure img{max-height:120mm;object-fit:contain;object-position:left top}
 .scroll{overflow:visible}
 thead{display:table-header-group}
 tr,figure,img,svg,.pair>div{break-inside:avoid;page-break-inside:avoid}
 h2,h3{break-after:avoid;page-break-after:avoid}
 a{color:inherit;text-decoration:none}
 table{font-size:8.5pt}
}
"#;
