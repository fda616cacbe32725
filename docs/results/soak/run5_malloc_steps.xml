<!-- stream time 2.0 s: held 86.14 -> 88.25 MB, in use 62.12 -> 63.03 MB -->
<malloc version="1">
<heap nr="0">
<sizes>
  <size from="33" to="33" total="1881" count="57"/>
  <size from="49" to="49" total="343" count="7"/>
  <size from="65" to="65" total="1820" count="28"/>
  <size from="81" to="81" total="1863" count="23"/>
  <size from="97" to="97" total="1552" count="16"/>
  <size from="145" to="145" total="580" count="4"/>
  <size from="161" to="161" total="161" count="1"/>
  <size from="177" to="177" total="354" count="2"/>
  <size from="193" to="193" total="193" count="1"/>
  <size from="241" to="241" total="241" count="1"/>
  <size from="257" to="257" total="257" count="1"/>
  <size from="337" to="337" total="1011" count="3"/>
  <size from="433" to="433" total="866" count="2"/>
  <size from="545" to="545" total="545" count="1"/>
  <size from="881" to="881" total="881" count="1"/>
  <size from="913" to="913" total="913" count="1"/>
  <size from="961" to="961" total="961" count="1"/>
  <size from="1041" to="1041" total="2082" count="2"/>
  <size from="1185" to="1185" total="1185" count="1"/>
  <size from="1889" to="1889" total="1889" count="1"/>
  <size from="2433" to="2433" total="2433" count="1"/>
  <size from="4065" to="4065" total="4065" count="1"/>
  <size from="4689" to="4753" total="9442" count="2"/>
  <size from="6161" to="6161" total="6161" count="1"/>
  <size from="8257" to="8257" total="8257" count="1"/>
  <size from="12913" to="16049" total="28962" count="2"/>
  <size from="21217" to="21889" total="43106" count="2"/>
  <size from="27201" to="27201" total="27201" count="1"/>
  <size from="30689" to="31953" total="125764" count="4"/>
  <size from="36849" to="36849" total="36849" count="1"/>
  <size from="41057" to="64817" total="607852" count="12"/>
  <size from="66673" to="96001" total="395285" count="5"/>
  <size from="103857" to="107873" total="317091" count="3"/>
  <size from="160017" to="160017" total="320034" count="2"/>
  <size from="276017" to="464177" total="740194" count="2"/>
  <size from="928001" to="1085537" total="2013538" count="2"/>
</sizes>
<total type="fast" count="0" size="0"/>
<total type="rest" count="197" size="11398756"/>
<system type="current" size="70316032"/>
<system type="max" size="70316032"/>
<aspace type="total" size="70316032"/>
<aspace type="mprotect" size="70316032"/>
</heap>
<heap nr="1">
<sizes>
  <size from="33" to="48" total="48" count="1"/>
  <size from="49" to="64" total="64" count="1"/>
  <size from="49" to="49" total="49" count="1"/>
  <size from="65" to="65" total="195" count="3"/>
  <size from="81" to="81" total="81" count="1"/>
  <size from="113" to="113" total="113" count="1"/>
  <size from="145" to="145" total="290" count="2"/>
  <size from="36385" to="36385" total="36385" count="1"/>
  <size from="62865" to="62865" total="62865" count="1"/>
  <size from="112337" to="112337" total="112337" count="1"/>
  <size from="311313" to="487249" total="6451263" count="15"/>
  <size from="524305" to="524353" total="1573011" count="3"/>
  <unsorted from="1073" to="1073" total="1073" count="1"/>
</sizes>
<total type="fast" count="2" size="112"/>
<total type="rest" count="31" size="10166062"/>
<system type="current" size="16371712"/>
<system type="max" size="16371712"/>
<aspace type="total" size="16371712"/>
<aspace type="mprotect" size="16371712"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="2">
<sizes>
  <size from="33" to="48" total="96" count="2"/>
  <size from="49" to="64" total="64" count="1"/>
  <size from="113" to="128" total="128" count="1"/>
  <size from="33" to="33" total="132" count="4"/>
  <size from="81" to="81" total="162" count="2"/>
  <size from="161" to="161" total="161" count="1"/>
  <size from="881" to="881" total="881" count="1"/>
  <size from="1457" to="1457" total="1457" count="1"/>
  <size from="2609" to="2609" total="2609" count="1"/>
  <size from="4881" to="4881" total="4881" count="1"/>
  <size from="14353" to="14353" total="14353" count="1"/>
  <size from="20065" to="20065" total="20065" count="1"/>
  <size from="47153" to="63729" total="110882" count="2"/>
  <size from="114001" to="114001" total="114001" count="1"/>
  <size from="244993" to="244993" total="244993" count="1"/>
  <size from="442385" to="442385" total="1769540" count="4"/>
  <unsorted from="33" to="1880033" total="1976869" count="5"/>
</sizes>
<total type="fast" count="4" size="288"/>
<total type="rest" count="27" size="4789066"/>
<system type="current" size="5709824"/>
<system type="max" size="5709824"/>
<aspace type="total" size="5709824"/>
<aspace type="mprotect" size="5709824"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="3">
<sizes>
  <size from="33" to="48" total="192" count="4"/>
  <size from="49" to="64" total="128" count="2"/>
  <size from="97" to="112" total="112" count="1"/>
  <size from="49" to="49" total="147" count="3"/>
  <size from="65" to="65" total="65" count="1"/>
  <size from="1265" to="1265" total="1265" count="1"/>
  <unsorted from="289" to="289" total="289" count="1"/>
</sizes>
<total type="fast" count="7" size="432"/>
<total type="rest" count="7" size="77542"/>
<system type="current" size="135168"/>
<system type="max" size="135168"/>
<aspace type="total" size="135168"/>
<aspace type="mprotect" size="135168"/>
<aspace type="subheaps" size="1"/>
</heap>
<total type="fast" count="13" size="832"/>
<total type="rest" count="262" size="26431426"/>
<total type="mmap" count="0" size="0"/>
<system type="current" size="92532736"/>
<system type="max" size="92532736"/>
<aspace type="total" size="92532736"/>
<aspace type="mprotect" size="92532736"/>
</malloc>
<!-- stream time 3.0 s: held 88.25 -> 89.11 MB, in use 63.03 -> 63.04 MB -->
<malloc version="1">
<heap nr="0">
<sizes>
  <size from="33" to="33" total="2013" count="61"/>
  <size from="49" to="49" total="392" count="8"/>
  <size from="65" to="65" total="1625" count="25"/>
  <size from="81" to="81" total="1863" count="23"/>
  <size from="97" to="97" total="1552" count="16"/>
  <size from="145" to="145" total="290" count="2"/>
  <size from="193" to="193" total="193" count="1"/>
  <size from="273" to="273" total="546" count="2"/>
  <size from="353" to="353" total="353" count="1"/>
  <size from="433" to="433" total="866" count="2"/>
  <size from="497" to="497" total="497" count="1"/>
  <size from="881" to="881" total="881" count="1"/>
  <size from="913" to="913" total="913" count="1"/>
  <size from="1041" to="1041" total="1041" count="1"/>
  <size from="1121" to="1121" total="1121" count="1"/>
  <size from="1889" to="1889" total="1889" count="1"/>
  <size from="4065" to="4065" total="4065" count="1"/>
  <size from="4753" to="4753" total="4753" count="1"/>
  <size from="6161" to="6161" total="6161" count="1"/>
  <size from="8257" to="8257" total="8257" count="1"/>
  <size from="14097" to="16049" total="30146" count="2"/>
  <size from="21889" to="21889" total="21889" count="1"/>
  <size from="31169" to="31953" total="95075" count="3"/>
  <size from="36849" to="36849" total="36849" count="1"/>
  <size from="37841" to="40065" total="77906" count="2"/>
  <size from="41057" to="64017" total="588460" count="12"/>
  <size from="66673" to="90241" total="587448" count="8"/>
  <size from="160017" to="160017" total="160017" count="1"/>
  <size from="224033" to="224033" total="224033" count="1"/>
  <size from="272033" to="480017" total="752050" count="2"/>
  <size from="1174193" to="1818545" total="2992738" count="2"/>
</sizes>
<total type="fast" count="0" size="0"/>
<total type="rest" count="187" size="12298506"/>
<system type="current" size="71217152"/>
<system type="max" size="71217152"/>
<aspace type="total" size="71217152"/>
<aspace type="mprotect" size="71217152"/>
</heap>
<heap nr="1">
<sizes>
  <size from="33" to="48" total="48" count="1"/>
  <size from="49" to="64" total="64" count="1"/>
  <size from="49" to="49" total="49" count="1"/>
  <size from="65" to="65" total="195" count="3"/>
  <size from="81" to="81" total="81" count="1"/>
  <size from="113" to="113" total="226" count="2"/>
  <size from="145" to="145" total="290" count="2"/>
  <size from="62865" to="62865" total="62865" count="1"/>
  <size from="112337" to="112337" total="112337" count="1"/>
  <size from="311313" to="487249" total="6451311" count="15"/>
  <size from="524305" to="524353" total="1573011" count="3"/>
  <unsorted from="25697" to="25697" total="25697" count="1"/>
</sizes>
<total type="fast" count="2" size="112"/>
<total type="rest" count="31" size="10154574"/>
<system type="current" size="16371712"/>
<system type="max" size="16371712"/>
<aspace type="total" size="16371712"/>
<aspace type="mprotect" size="16371712"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="2">
<sizes>
  <size from="33" to="48" total="96" count="2"/>
  <size from="49" to="64" total="64" count="1"/>
  <size from="33" to="33" total="33" count="1"/>
  <size from="49" to="49" total="49" count="1"/>
  <size from="65" to="65" total="65" count="1"/>
  <size from="81" to="81" total="81" count="1"/>
  <size from="97" to="97" total="97" count="1"/>
  <size from="129" to="129" total="129" count="1"/>
  <size from="145" to="145" total="145" count="1"/>
  <size from="161" to="161" total="322" count="2"/>
  <size from="321" to="321" total="321" count="1"/>
  <size from="353" to="353" total="353" count="1"/>
  <size from="465" to="465" total="1395" count="3"/>
  <size from="481" to="481" total="481" count="1"/>
  <size from="529" to="529" total="529" count="1"/>
  <size from="785" to="785" total="3140" count="4"/>
  <size from="881" to="881" total="881" count="1"/>
  <size from="1041" to="1041" total="1041" count="1"/>
  <size from="1105" to="1105" total="1105" count="1"/>
  <size from="2609" to="2609" total="2609" count="1"/>
  <size from="4353" to="4353" total="4353" count="1"/>
  <size from="63729" to="63729" total="63729" count="1"/>
  <size from="442385" to="442385" total="1769540" count="4"/>
  <unsorted from="65" to="1880209" total="2417817" count="9"/>
</sizes>
<total type="fast" count="3" size="160"/>
<total type="rest" count="40" size="4796295"/>
<system type="current" size="5709824"/>
<system type="max" size="5709824"/>
<aspace type="total" size="5709824"/>
<aspace type="mprotect" size="5709824"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="3">
<sizes>
  <size from="33" to="48" total="384" count="8"/>
  <size from="49" to="64" total="128" count="2"/>
  <size from="97" to="112" total="560" count="5"/>
  <size from="49" to="49" total="196" count="4"/>
  <size from="65" to="65" total="455" count="7"/>
  <size from="353" to="353" total="353" count="1"/>
  <unsorted from="209" to="321" total="530" count="2"/>
</sizes>
<total type="fast" count="15" size="1072"/>
<total type="rest" count="15" size="75582"/>
<system type="current" size="135168"/>
<system type="max" size="135168"/>
<aspace type="total" size="135168"/>
<aspace type="mprotect" size="135168"/>
<aspace type="subheaps" size="1"/>
</heap>
<total type="fast" count="20" size="1344"/>
<total type="rest" count="273" size="27324957"/>
<total type="mmap" count="0" size="0"/>
<system type="current" size="93433856"/>
<system type="max" size="93433856"/>
<aspace type="total" size="93433856"/>
<aspace type="mprotect" size="93433856"/>
</malloc>
<!-- stream time 5.0 s: held 89.11 -> 90.93 MB, in use 63.05 -> 64.91 MB -->
<malloc version="1">
<heap nr="0">
<sizes>
  <size from="33" to="33" total="2046" count="62"/>
  <size from="49" to="49" total="441" count="9"/>
  <size from="65" to="65" total="1690" count="26"/>
  <size from="81" to="81" total="1944" count="24"/>
  <size from="97" to="97" total="1552" count="16"/>
  <size from="145" to="145" total="145" count="1"/>
  <size from="177" to="177" total="354" count="2"/>
  <size from="193" to="193" total="193" count="1"/>
  <size from="273" to="273" total="273" count="1"/>
  <size from="321" to="321" total="321" count="1"/>
  <size from="353" to="353" total="353" count="1"/>
  <size from="433" to="433" total="433" count="1"/>
  <size from="497" to="497" total="497" count="1"/>
  <size from="913" to="913" total="913" count="1"/>
  <size from="1041" to="1041" total="2082" count="2"/>
  <size from="1569" to="1569" total="1569" count="1"/>
  <size from="2721" to="2721" total="2721" count="1"/>
  <size from="3105" to="3105" total="3105" count="1"/>
  <size from="6161" to="6161" total="6161" count="1"/>
  <size from="8257" to="8257" total="8257" count="1"/>
  <size from="15825" to="15825" total="15825" count="1"/>
  <size from="20801" to="21889" total="42690" count="2"/>
  <size from="26465" to="26465" total="26465" count="1"/>
  <size from="36849" to="36849" total="36849" count="1"/>
  <size from="40065" to="40065" total="40065" count="1"/>
  <size from="41057" to="63505" total="450105" count="9"/>
  <size from="68785" to="93441" total="424421" count="5"/>
  <size from="106529" to="112017" total="330563" count="3"/>
  <size from="181121" to="186273" total="367394" count="2"/>
  <size from="405761" to="405761" total="405761" count="1"/>
  <size from="1099409" to="1920017" total="4779443" count="3"/>
  <unsorted from="641" to="641" total="641" count="1"/>
</sizes>
<total type="fast" count="0" size="0"/>
<total type="rest" count="185" size="14213464"/>
<system type="current" size="71217152"/>
<system type="max" size="71217152"/>
<aspace type="total" size="71217152"/>
<aspace type="mprotect" size="71217152"/>
</heap>
<heap nr="1">
<sizes>
  <size from="49" to="64" total="64" count="1"/>
  <size from="49" to="49" total="49" count="1"/>
  <size from="65" to="65" total="195" count="3"/>
  <size from="81" to="81" total="1215" count="15"/>
  <size from="97" to="97" total="873" count="9"/>
  <size from="129" to="129" total="1032" count="8"/>
  <size from="161" to="161" total="1449" count="9"/>
  <size from="177" to="177" total="177" count="1"/>
  <size from="945" to="945" total="945" count="1"/>
  <size from="1073" to="1073" total="1073" count="1"/>
  <size from="1409" to="1409" total="1409" count="1"/>
  <size from="25009" to="25009" total="25009" count="1"/>
  <size from="58945" to="58945" total="58945" count="1"/>
  <size from="112337" to="112337" total="112337" count="1"/>
  <size from="311313" to="487249" total="6451359" count="15"/>
  <size from="524353" to="524353" total="1573059" count="3"/>
  <unsorted from="129" to="129" total="129" count="1"/>
</sizes>
<total type="fast" count="1" size="64"/>
<total type="rest" count="72" size="8230423"/>
<system type="current" size="18284544"/>
<system type="max" size="18284544"/>
<aspace type="total" size="18284544"/>
<aspace type="mprotect" size="18284544"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="2">
<sizes>
  <size from="33" to="48" total="144" count="3"/>
  <size from="49" to="64" total="64" count="1"/>
  <size from="81" to="96" total="96" count="1"/>
  <size from="81" to="81" total="81" count="1"/>
  <size from="97" to="97" total="194" count="2"/>
  <size from="113" to="113" total="113" count="1"/>
  <size from="145" to="145" total="1015" count="7"/>
  <size from="161" to="161" total="805" count="5"/>
  <size from="177" to="177" total="354" count="2"/>
  <size from="209" to="209" total="209" count="1"/>
  <size from="321" to="321" total="321" count="1"/>
  <size from="465" to="465" total="465" count="1"/>
  <size from="481" to="481" total="962" count="2"/>
  <size from="3121" to="3121" total="3121" count="1"/>
  <size from="18529" to="18529" total="18529" count="1"/>
  <size from="44945" to="44945" total="44945" count="1"/>
  <size from="95969" to="95969" total="95969" count="1"/>
  <size from="114001" to="114001" total="114001" count="1"/>
  <size from="442385" to="442385" total="1769540" count="4"/>
  <unsorted from="49" to="1880033" total="2190854" count="6"/>
</sizes>
<total type="fast" count="5" size="304"/>
<total type="rest" count="39" size="4769558"/>
<system type="current" size="5709824"/>
<system type="max" size="5709824"/>
<aspace type="total" size="5709824"/>
<aspace type="mprotect" size="5709824"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="3">
<sizes>
  <size from="33" to="48" total="48" count="1"/>
  <size from="49" to="64" total="128" count="2"/>
  <size from="97" to="112" total="560" count="5"/>
  <size from="33" to="33" total="198" count="6"/>
  <size from="49" to="49" total="294" count="6"/>
  <size from="65" to="65" total="585" count="9"/>
  <size from="129" to="129" total="258" count="2"/>
  <size from="161" to="161" total="966" count="6"/>
  <size from="177" to="177" total="177" count="1"/>
  <unsorted from="321" to="321" total="321" count="1"/>
</sizes>
<total type="fast" count="8" size="736"/>
<total type="rest" count="32" size="60527"/>
<system type="current" size="135168"/>
<system type="max" size="135168"/>
<aspace type="total" size="135168"/>
<aspace type="mprotect" size="135168"/>
<aspace type="subheaps" size="1"/>
</heap>
<total type="fast" count="14" size="1104"/>
<total type="rest" count="328" size="27273972"/>
<total type="mmap" count="0" size="0"/>
<system type="current" size="95346688"/>
<system type="max" size="95346688"/>
<aspace type="total" size="95346688"/>
<aspace type="mprotect" size="95346688"/>
</malloc>
<!-- stream time 6.0 s: held 90.93 -> 92.77 MB, in use 64.91 -> 64.93 MB -->
<malloc version="1">
<heap nr="0">
<sizes>
  <size from="33" to="33" total="2079" count="63"/>
  <size from="49" to="49" total="392" count="8"/>
  <size from="65" to="65" total="1560" count="24"/>
  <size from="81" to="81" total="1863" count="23"/>
  <size from="97" to="97" total="776" count="8"/>
  <size from="145" to="145" total="290" count="2"/>
  <size from="193" to="193" total="193" count="1"/>
  <size from="321" to="321" total="321" count="1"/>
  <size from="353" to="353" total="353" count="1"/>
  <size from="497" to="497" total="497" count="1"/>
  <size from="913" to="913" total="913" count="1"/>
  <size from="1041" to="1041" total="1041" count="1"/>
  <size from="1089" to="1089" total="1089" count="1"/>
  <size from="1569" to="1569" total="1569" count="1"/>
  <size from="2625" to="2625" total="2625" count="1"/>
  <size from="6161" to="6161" total="6161" count="1"/>
  <size from="7889" to="7889" total="7889" count="1"/>
  <size from="8257" to="8257" total="8257" count="1"/>
  <size from="21761" to="21889" total="43650" count="2"/>
  <size from="29425" to="29425" total="29425" count="1"/>
  <size from="36849" to="36849" total="36849" count="1"/>
  <size from="40065" to="40065" total="40065" count="1"/>
  <size from="41057" to="64017" total="667933" count="13"/>
  <size from="68785" to="94081" total="467078" count="6"/>
  <size from="112017" to="112017" total="336051" count="3"/>
  <size from="160017" to="160017" total="160017" count="1"/>
  <size from="290769" to="384049" total="674818" count="2"/>
  <size from="592049" to="1760033" total="4458612" count="4"/>
  <unsorted from="641" to="641" total="641" count="1"/>
</sizes>
<total type="fast" count="0" size="0"/>
<total type="rest" count="176" size="14211199"/>
<system type="current" size="71217152"/>
<system type="max" size="71217152"/>
<aspace type="total" size="71217152"/>
<aspace type="mprotect" size="71217152"/>
</heap>
<heap nr="1">
<sizes>
  <size from="33" to="48" total="48" count="1"/>
  <size from="49" to="64" total="128" count="2"/>
  <size from="33" to="33" total="33" count="1"/>
  <size from="49" to="49" total="147" count="3"/>
  <size from="65" to="65" total="130" count="2"/>
  <size from="81" to="81" total="1296" count="16"/>
  <size from="97" to="97" total="873" count="9"/>
  <size from="129" to="129" total="1161" count="9"/>
  <size from="145" to="145" total="145" count="1"/>
  <size from="161" to="161" total="1449" count="9"/>
  <size from="177" to="177" total="354" count="2"/>
  <size from="57409" to="57409" total="57409" count="1"/>
  <size from="111249" to="112337" total="223586" count="2"/>
  <size from="200017" to="200017" total="200017" count="1"/>
  <size from="344081" to="479969" total="6132766" count="14"/>
  <size from="524305" to="524353" total="1573011" count="3"/>
  <unsorted from="18241" to="18241" total="18241" count="1"/>
</sizes>
<total type="fast" count="3" size="176"/>
<total type="rest" count="75" size="10136906"/>
<system type="current" size="20209664"/>
<system type="max" size="20209664"/>
<aspace type="total" size="20209664"/>
<aspace type="mprotect" size="20209664"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="2">
<sizes>
  <size from="33" to="48" total="96" count="2"/>
  <size from="49" to="64" total="64" count="1"/>
  <size from="113" to="128" total="128" count="1"/>
  <size from="49" to="49" total="98" count="2"/>
  <size from="65" to="65" total="65" count="1"/>
  <size from="81" to="81" total="81" count="1"/>
  <size from="97" to="97" total="194" count="2"/>
  <size from="113" to="113" total="226" count="2"/>
  <size from="145" to="145" total="870" count="6"/>
  <size from="161" to="161" total="805" count="5"/>
  <size from="177" to="177" total="354" count="2"/>
  <size from="193" to="193" total="386" count="2"/>
  <size from="337" to="337" total="337" count="1"/>
  <size from="465" to="465" total="465" count="1"/>
  <size from="481" to="481" total="481" count="1"/>
  <size from="545" to="545" total="545" count="1"/>
  <size from="865" to="865" total="865" count="1"/>
  <size from="1105" to="1105" total="1105" count="1"/>
  <size from="3121" to="3121" total="3121" count="1"/>
  <size from="63537" to="63537" total="63537" count="1"/>
  <size from="96033" to="96033" total="96033" count="1"/>
  <size from="442385" to="442385" total="1769540" count="4"/>
  <unsorted from="49" to="1880033" total="2303814" count="6"/>
</sizes>
<total type="fast" count="4" size="288"/>
<total type="rest" count="43" size="4771002"/>
<system type="current" size="5709824"/>
<system type="max" size="5709824"/>
<aspace type="total" size="5709824"/>
<aspace type="mprotect" size="5709824"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="3">
<sizes>
  <size from="33" to="48" total="48" count="1"/>
  <size from="49" to="64" total="128" count="2"/>
  <size from="97" to="112" total="784" count="7"/>
  <size from="33" to="33" total="66" count="2"/>
  <size from="49" to="49" total="343" count="7"/>
  <size from="65" to="65" total="520" count="8"/>
  <size from="129" to="129" total="258" count="2"/>
  <size from="161" to="161" total="805" count="5"/>
  <size from="177" to="177" total="354" count="2"/>
  <size from="369" to="369" total="369" count="1"/>
  <size from="385" to="385" total="1155" count="3"/>
  <size from="449" to="449" total="449" count="1"/>
  <size from="481" to="481" total="481" count="1"/>
  <size from="577" to="577" total="577" count="1"/>
  <size from="769" to="769" total="1538" count="2"/>
  <unsorted from="321" to="369" total="690" count="2"/>
</sizes>
<total type="fast" count="10" size="960"/>
<total type="rest" count="38" size="64693"/>
<system type="current" size="135168"/>
<system type="max" size="135168"/>
<aspace type="total" size="135168"/>
<aspace type="mprotect" size="135168"/>
<aspace type="subheaps" size="1"/>
</heap>
<total type="fast" count="17" size="1424"/>
<total type="rest" count="332" size="29183800"/>
<total type="mmap" count="0" size="0"/>
<system type="current" size="97271808"/>
<system type="max" size="97271808"/>
<aspace type="total" size="97271808"/>
<aspace type="mprotect" size="97271808"/>
</malloc>
<!-- stream time 15.0 s: held 93.26 -> 94.59 MB, in use 65.00 -> 65.00 MB -->
<malloc version="1">
<heap nr="0">
<sizes>
  <size from="33" to="33" total="2310" count="70"/>
  <size from="49" to="49" total="588" count="12"/>
  <size from="65" to="65" total="2210" count="34"/>
  <size from="81" to="81" total="2268" count="28"/>
  <size from="97" to="97" total="1164" count="12"/>
  <size from="129" to="129" total="129" count="1"/>
  <size from="145" to="145" total="435" count="3"/>
  <size from="193" to="193" total="193" count="1"/>
  <size from="225" to="225" total="225" count="1"/>
  <size from="257" to="257" total="257" count="1"/>
  <size from="433" to="433" total="433" count="1"/>
  <size from="1041" to="1041" total="2082" count="2"/>
  <size from="1537" to="1537" total="1537" count="1"/>
  <size from="18321" to="18321" total="18321" count="1"/>
  <size from="26257" to="26257" total="26257" count="1"/>
  <size from="28689" to="28689" total="28689" count="1"/>
  <size from="36849" to="36849" total="36849" count="1"/>
  <size from="40065" to="40065" total="40065" count="1"/>
  <size from="41057" to="55185" total="332887" count="7"/>
  <size from="68785" to="75313" total="144098" count="2"/>
  <size from="112017" to="112017" total="336051" count="3"/>
  <size from="175521" to="175521" total="175521" count="1"/>
  <size from="320001" to="320001" total="320001" count="1"/>
  <size from="1215969" to="2115441" total="5421987" count="3"/>
  <unsorted from="7249" to="7249" total="7249" count="1"/>
</sizes>
<total type="fast" count="0" size="0"/>
<total type="rest" count="191" size="14159998"/>
<system type="current" size="71217152"/>
<system type="max" size="71217152"/>
<aspace type="total" size="71217152"/>
<aspace type="mprotect" size="71217152"/>
</heap>
<heap nr="1">
<sizes>
  <size from="49" to="64" total="64" count="1"/>
  <size from="33" to="33" total="231" count="7"/>
  <size from="49" to="49" total="49" count="1"/>
  <size from="65" to="65" total="130" count="2"/>
  <size from="81" to="81" total="324" count="4"/>
  <size from="97" to="97" total="388" count="4"/>
  <size from="113" to="113" total="226" count="2"/>
  <size from="129" to="129" total="129" count="1"/>
  <size from="145" to="145" total="1015" count="7"/>
  <size from="321" to="321" total="963" count="3"/>
  <size from="417" to="417" total="417" count="1"/>
  <size from="465" to="465" total="1395" count="3"/>
  <size from="545" to="545" total="1090" count="2"/>
  <size from="561" to="561" total="561" count="1"/>
  <size from="625" to="625" total="625" count="1"/>
  <size from="961" to="961" total="961" count="1"/>
  <size from="1489" to="1489" total="1489" count="1"/>
  <size from="2609" to="2609" total="2609" count="1"/>
  <size from="7985" to="7985" total="7985" count="1"/>
  <size from="58449" to="58449" total="58449" count="1"/>
  <size from="112257" to="112257" total="112257" count="1"/>
  <size from="311313" to="519953" total="6964416" count="16"/>
  <size from="524353" to="1920017" total="4893029" count="5"/>
  <unsorted from="129" to="129" total="129" count="1"/>
</sizes>
<total type="fast" count="1" size="64"/>
<total type="rest" count="68" size="12052051"/>
<system type="current" size="22126592"/>
<system type="max" size="22126592"/>
<aspace type="total" size="22126592"/>
<aspace type="mprotect" size="22126592"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="2">
<sizes>
  <size from="33" to="48" total="96" count="2"/>
  <size from="113" to="128" total="128" count="1"/>
  <size from="49" to="49" total="441" count="9"/>
  <size from="65" to="65" total="130" count="2"/>
  <size from="81" to="81" total="162" count="2"/>
  <size from="97" to="97" total="388" count="4"/>
  <size from="113" to="113" total="339" count="3"/>
  <size from="129" to="129" total="516" count="4"/>
  <size from="161" to="161" total="322" count="2"/>
  <size from="177" to="177" total="177" count="1"/>
  <size from="417" to="417" total="417" count="1"/>
  <size from="1041" to="1041" total="1041" count="1"/>
  <size from="63537" to="63537" total="63537" count="1"/>
  <size from="95361" to="95361" total="95361" count="1"/>
  <size from="442385" to="442385" total="1769540" count="4"/>
  <unsorted from="33" to="1880209" total="2292696" count="8"/>
</sizes>
<total type="fast" count="3" size="224"/>
<total type="rest" count="44" size="4753147"/>
<system type="current" size="5709824"/>
<system type="max" size="5709824"/>
<aspace type="total" size="5709824"/>
<aspace type="mprotect" size="5709824"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="3">
<sizes>
  <size from="33" to="48" total="48" count="1"/>
  <size from="49" to="64" total="128" count="2"/>
  <size from="97" to="112" total="12992" count="116"/>
  <size from="113" to="128" total="1024" count="8"/>
  <size from="33" to="33" total="231" count="7"/>
  <size from="49" to="49" total="490" count="10"/>
  <size from="65" to="65" total="975" count="15"/>
  <size from="81" to="81" total="81" count="1"/>
  <size from="97" to="97" total="194" count="2"/>
  <size from="113" to="113" total="226" count="2"/>
  <size from="145" to="145" total="290" count="2"/>
  <size from="177" to="177" total="354" count="2"/>
  <size from="337" to="337" total="337" count="1"/>
  <size from="577" to="577" total="1154" count="2"/>
  <size from="689" to="689" total="689" count="1"/>
  <size from="945" to="945" total="945" count="1"/>
  <size from="1953" to="1953" total="1953" count="1"/>
  <unsorted from="145" to="1233" total="2600" count="8"/>
</sizes>
<total type="fast" count="127" size="14192"/>
<total type="rest" count="56" size="47047"/>
<system type="current" size="135168"/>
<system type="max" size="135168"/>
<aspace type="total" size="135168"/>
<aspace type="mprotect" size="135168"/>
<aspace type="subheaps" size="1"/>
</heap>
<total type="fast" count="131" size="14480"/>
<total type="rest" count="359" size="31012243"/>
<total type="mmap" count="0" size="0"/>
<system type="current" size="99188736"/>
<system type="max" size="99188736"/>
<aspace type="total" size="99188736"/>
<aspace type="mprotect" size="99188736"/>
</malloc>
<!-- stream time 34.0 s: held 95.26 -> 97.68 MB, in use 67.08 -> 69.08 MB -->
<malloc version="1">
<heap nr="0">
<sizes>
  <size from="33" to="33" total="2079" count="63"/>
  <size from="49" to="49" total="882" count="18"/>
  <size from="65" to="65" total="2730" count="42"/>
  <size from="81" to="81" total="2430" count="30"/>
  <size from="97" to="97" total="1455" count="15"/>
  <size from="113" to="113" total="2034" count="18"/>
  <size from="129" to="129" total="258" count="2"/>
  <size from="161" to="161" total="161" count="1"/>
  <size from="177" to="177" total="177" count="1"/>
  <size from="193" to="193" total="579" count="3"/>
  <size from="209" to="209" total="1045" count="5"/>
  <size from="225" to="225" total="675" count="3"/>
  <size from="241" to="241" total="723" count="3"/>
  <size from="257" to="257" total="257" count="1"/>
  <size from="289" to="289" total="578" count="2"/>
  <size from="305" to="305" total="305" count="1"/>
  <size from="321" to="321" total="963" count="3"/>
  <size from="337" to="337" total="337" count="1"/>
  <size from="353" to="353" total="353" count="1"/>
  <size from="385" to="385" total="385" count="1"/>
  <size from="401" to="401" total="401" count="1"/>
  <size from="449" to="449" total="449" count="1"/>
  <size from="497" to="497" total="994" count="2"/>
  <size from="545" to="545" total="545" count="1"/>
  <size from="561" to="561" total="561" count="1"/>
  <size from="641" to="641" total="641" count="1"/>
  <size from="673" to="673" total="673" count="1"/>
  <size from="1537" to="1537" total="1537" count="1"/>
  <size from="23233" to="23233" total="23233" count="1"/>
  <size from="36401" to="36401" total="36401" count="1"/>
  <size from="40065" to="40561" total="80626" count="2"/>
  <size from="42577" to="59169" total="254453" count="5"/>
  <size from="68785" to="82881" total="226035" count="3"/>
  <size from="109329" to="112017" total="557397" count="5"/>
  <size from="220977" to="220977" total="220977" count="1"/>
  <size from="521793" to="521793" total="521793" count="1"/>
  <size from="996993" to="2115441" total="4872451" count="3"/>
  <unsorted from="4769" to="4769" total="4769" count="1"/>
</sizes>
<total type="fast" count="0" size="0"/>
<total type="rest" count="247" size="14080534"/>
<system type="current" size="71217152"/>
<system type="max" size="71217152"/>
<aspace type="total" size="71217152"/>
<aspace type="mprotect" size="71217152"/>
</heap>
<heap nr="1">
<sizes>
  <size from="49" to="64" total="128" count="2"/>
  <size from="33" to="33" total="198" count="6"/>
  <size from="65" to="65" total="65" count="1"/>
  <size from="81" to="81" total="162" count="2"/>
  <size from="97" to="97" total="582" count="6"/>
  <size from="113" to="113" total="113" count="1"/>
  <size from="129" to="129" total="129" count="1"/>
  <size from="321" to="321" total="321" count="1"/>
  <size from="465" to="465" total="465" count="1"/>
  <size from="513" to="513" total="513" count="1"/>
  <size from="545" to="545" total="545" count="1"/>
  <size from="769" to="769" total="769" count="1"/>
  <size from="785" to="785" total="1570" count="2"/>
  <size from="833" to="833" total="833" count="1"/>
  <size from="849" to="849" total="849" count="1"/>
  <size from="897" to="897" total="897" count="1"/>
  <size from="929" to="929" total="929" count="1"/>
  <size from="945" to="945" total="1890" count="2"/>
  <size from="1041" to="1041" total="1041" count="1"/>
  <size from="1265" to="1265" total="1265" count="1"/>
  <size from="1425" to="1425" total="1425" count="1"/>
  <size from="1569" to="1569" total="1569" count="1"/>
  <size from="2161" to="2161" total="2161" count="1"/>
  <size from="3073" to="3073" total="3073" count="1"/>
  <size from="3313" to="3313" total="3313" count="1"/>
  <size from="8849" to="8849" total="8849" count="1"/>
  <size from="59025" to="59025" total="59025" count="1"/>
  <size from="111185" to="112305" total="223490" count="2"/>
  <size from="200081" to="200081" total="200081" count="1"/>
  <size from="344081" to="480801" total="6133118" count="14"/>
  <size from="524353" to="1920017" total="3493076" count="4"/>
</sizes>
<total type="fast" count="2" size="128"/>
<total type="rest" count="61" size="10668588"/>
<system type="current" size="22827008"/>
<system type="max" size="22827008"/>
<aspace type="total" size="22827008"/>
<aspace type="mprotect" size="22827008"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="2">
<sizes>
  <size from="33" to="48" total="48" count="1"/>
  <size from="49" to="64" total="64" count="1"/>
  <size from="113" to="128" total="128" count="1"/>
  <size from="33" to="33" total="66" count="2"/>
  <size from="49" to="49" total="196" count="4"/>
  <size from="65" to="65" total="195" count="3"/>
  <size from="81" to="81" total="162" count="2"/>
  <size from="97" to="97" total="291" count="3"/>
  <size from="113" to="113" total="226" count="2"/>
  <size from="129" to="129" total="516" count="4"/>
  <size from="177" to="177" total="177" count="1"/>
  <size from="193" to="193" total="386" count="2"/>
  <size from="209" to="209" total="209" count="1"/>
  <size from="337" to="337" total="674" count="2"/>
  <size from="401" to="401" total="401" count="1"/>
  <size from="417" to="417" total="834" count="2"/>
  <size from="481" to="481" total="481" count="1"/>
  <size from="497" to="497" total="497" count="1"/>
  <size from="561" to="561" total="561" count="1"/>
  <size from="593" to="593" total="593" count="1"/>
  <size from="641" to="641" total="641" count="1"/>
  <size from="881" to="881" total="881" count="1"/>
  <size from="1041" to="1041" total="2082" count="2"/>
  <size from="3809" to="3809" total="3809" count="1"/>
  <size from="94289" to="94289" total="94289" count="1"/>
  <size from="442385" to="442433" total="2211973" count="5"/>
  <unsorted from="33" to="1880033" total="2329625" count="9"/>
</sizes>
<total type="fast" count="3" size="240"/>
<total type="rest" count="54" size="5177637"/>
<system type="current" size="8249344"/>
<system type="max" size="8249344"/>
<aspace type="total" size="8249344"/>
<aspace type="mprotect" size="8249344"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="3">
<sizes>
  <size from="17" to="32" total="128" count="4"/>
  <size from="33" to="48" total="432" count="9"/>
  <size from="49" to="64" total="1024" count="16"/>
  <size from="97" to="112" total="13776" count="123"/>
  <size from="113" to="128" total="6016" count="47"/>
  <size from="33" to="33" total="33" count="1"/>
  <size from="65" to="65" total="585" count="9"/>
  <size from="81" to="81" total="648" count="8"/>
  <size from="97" to="97" total="679" count="7"/>
  <size from="113" to="113" total="226" count="2"/>
  <size from="129" to="129" total="258" count="2"/>
  <size from="161" to="161" total="161" count="1"/>
</sizes>
<total type="fast" count="199" size="21376"/>
<total type="rest" count="31" size="36174"/>
<system type="current" size="135168"/>
<system type="max" size="135168"/>
<aspace type="total" size="135168"/>
<aspace type="mprotect" size="135168"/>
<aspace type="subheaps" size="1"/>
</heap>
<total type="fast" count="204" size="21744"/>
<total type="rest" count="393" size="29962933"/>
<total type="mmap" count="0" size="0"/>
<system type="current" size="102428672"/>
<system type="max" size="102428672"/>
<aspace type="total" size="102428672"/>
<aspace type="mprotect" size="102428672"/>
</malloc>
<!-- stream time 45.0 s: held 97.68 -> 99.02 MB, in use 69.09 -> 69.09 MB -->
<malloc version="1">
<heap nr="0">
<sizes>
  <size from="33" to="33" total="2145" count="65"/>
  <size from="49" to="49" total="490" count="10"/>
  <size from="65" to="65" total="2665" count="41"/>
  <size from="81" to="81" total="2106" count="26"/>
  <size from="97" to="97" total="1455" count="15"/>
  <size from="113" to="113" total="1243" count="11"/>
  <size from="129" to="129" total="258" count="2"/>
  <size from="241" to="241" total="241" count="1"/>
  <size from="257" to="257" total="514" count="2"/>
  <size from="273" to="273" total="273" count="1"/>
  <size from="289" to="289" total="578" count="2"/>
  <size from="321" to="321" total="321" count="1"/>
  <size from="337" to="337" total="337" count="1"/>
  <size from="353" to="353" total="706" count="2"/>
  <size from="369" to="369" total="738" count="2"/>
  <size from="401" to="401" total="1604" count="4"/>
  <size from="481" to="481" total="962" count="2"/>
  <size from="497" to="497" total="1491" count="3"/>
  <size from="513" to="513" total="513" count="1"/>
  <size from="529" to="529" total="1587" count="3"/>
  <size from="545" to="545" total="1635" count="3"/>
  <size from="593" to="593" total="1186" count="2"/>
  <size from="609" to="609" total="609" count="1"/>
  <size from="641" to="641" total="641" count="1"/>
  <size from="657" to="657" total="657" count="1"/>
  <size from="673" to="673" total="1346" count="2"/>
  <size from="689" to="689" total="689" count="1"/>
  <size from="753" to="753" total="753" count="1"/>
  <size from="849" to="849" total="849" count="1"/>
  <size from="865" to="865" total="865" count="1"/>
  <size from="897" to="897" total="897" count="1"/>
  <size from="1041" to="1041" total="1041" count="1"/>
  <size from="1169" to="1169" total="1169" count="1"/>
  <size from="1409" to="1409" total="1409" count="1"/>
  <size from="1473" to="1473" total="1473" count="1"/>
  <size from="1537" to="1537" total="1537" count="1"/>
  <size from="8881" to="8881" total="8881" count="1"/>
  <size from="23377" to="23377" total="23377" count="1"/>
  <size from="26257" to="26257" total="26257" count="1"/>
  <size from="36401" to="36401" total="36401" count="1"/>
  <size from="40065" to="40065" total="40065" count="1"/>
  <size from="42577" to="59169" total="252661" count="5"/>
  <size from="68785" to="74369" total="143154" count="2"/>
  <size from="108961" to="112017" total="666358" count="6"/>
  <size from="160017" to="160017" total="160017" count="1"/>
  <size from="266913" to="480017" total="746930" count="2"/>
  <size from="815889" to="2115441" total="4691347" count="3"/>
  <unsorted from="3889" to="3889" total="3889" count="1"/>
</sizes>
<total type="fast" count="0" size="0"/>
<total type="rest" count="241" size="14094512"/>
<system type="current" size="71217152"/>
<system type="max" size="71217152"/>
<aspace type="total" size="71217152"/>
<aspace type="mprotect" size="71217152"/>
</heap>
<heap nr="1">
<sizes>
  <size from="33" to="48" total="48" count="1"/>
  <size from="49" to="64" total="64" count="1"/>
  <size from="65" to="80" total="160" count="2"/>
  <size from="33" to="33" total="396" count="12"/>
  <size from="97" to="97" total="194" count="2"/>
  <size from="113" to="113" total="226" count="2"/>
  <size from="369" to="369" total="738" count="2"/>
  <size from="385" to="385" total="385" count="1"/>
  <size from="545" to="545" total="545" count="1"/>
  <size from="785" to="785" total="1570" count="2"/>
  <size from="833" to="833" total="833" count="1"/>
  <size from="849" to="849" total="849" count="1"/>
  <size from="897" to="897" total="897" count="1"/>
  <size from="929" to="929" total="929" count="1"/>
  <size from="945" to="945" total="1890" count="2"/>
  <size from="1201" to="1201" total="1201" count="1"/>
  <size from="1265" to="1265" total="1265" count="1"/>
  <size from="1425" to="1425" total="1425" count="1"/>
  <size from="1569" to="1569" total="1569" count="1"/>
  <size from="2161" to="2161" total="2161" count="1"/>
  <size from="3073" to="3073" total="3073" count="1"/>
  <size from="3313" to="3313" total="3313" count="1"/>
  <size from="8849" to="8849" total="8849" count="1"/>
  <size from="59025" to="59025" total="59025" count="1"/>
  <size from="112257" to="112257" total="112257" count="1"/>
  <size from="311313" to="480801" total="6444335" count="15"/>
  <size from="524353" to="1920017" total="5413045" count="5"/>
  <unsorted from="33" to="33" total="33" count="1"/>
</sizes>
<total type="fast" count="4" size="272"/>
<total type="rest" count="60" size="12063995"/>
<system type="current" size="24223744"/>
<system type="max" size="24223744"/>
<aspace type="total" size="24223744"/>
<aspace type="mprotect" size="24223744"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="2">
<sizes>
  <size from="33" to="48" total="48" count="1"/>
  <size from="49" to="64" total="64" count="1"/>
  <size from="113" to="128" total="128" count="1"/>
  <size from="33" to="33" total="33" count="1"/>
  <size from="49" to="49" total="490" count="10"/>
  <size from="65" to="65" total="325" count="5"/>
  <size from="81" to="81" total="162" count="2"/>
  <size from="97" to="97" total="388" count="4"/>
  <size from="113" to="113" total="339" count="3"/>
  <size from="129" to="129" total="516" count="4"/>
  <size from="145" to="145" total="435" count="3"/>
  <size from="209" to="209" total="209" count="1"/>
  <size from="273" to="273" total="273" count="1"/>
  <size from="593" to="593" total="593" count="1"/>
  <size from="1041" to="1041" total="2082" count="2"/>
  <size from="3809" to="3809" total="3809" count="1"/>
  <size from="19857" to="19857" total="19857" count="1"/>
  <size from="114001" to="114001" total="114001" count="1"/>
  <size from="442385" to="442385" total="1769540" count="4"/>
  <unsorted from="33" to="1880177" total="2290221" count="13"/>
</sizes>
<total type="fast" count="3" size="240"/>
<total type="rest" count="58" size="5173593"/>
<system type="current" size="8249344"/>
<system type="max" size="8249344"/>
<aspace type="total" size="8249344"/>
<aspace type="mprotect" size="8249344"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="3">
<sizes>
  <size from="17" to="32" total="128" count="4"/>
  <size from="33" to="48" total="432" count="9"/>
  <size from="49" to="64" total="1024" count="16"/>
  <size from="97" to="112" total="13776" count="123"/>
  <size from="113" to="128" total="6400" count="50"/>
  <size from="33" to="33" total="33" count="1"/>
  <size from="65" to="65" total="520" count="8"/>
  <size from="81" to="81" total="567" count="7"/>
  <size from="97" to="97" total="679" count="7"/>
  <size from="113" to="113" total="226" count="2"/>
  <size from="129" to="129" total="129" count="1"/>
  <size from="385" to="385" total="385" count="1"/>
  <unsorted from="145" to="289" total="707" count="3"/>
</sizes>
<total type="fast" count="202" size="21760"/>
<total type="rest" count="31" size="21726"/>
<system type="current" size="135168"/>
<system type="max" size="135168"/>
<aspace type="total" size="135168"/>
<aspace type="mprotect" size="135168"/>
<aspace type="subheaps" size="1"/>
</heap>
<total type="fast" count="209" size="22272"/>
<total type="rest" count="390" size="31353826"/>
<total type="mmap" count="0" size="0"/>
<system type="current" size="103825408"/>
<system type="max" size="103825408"/>
<aspace type="total" size="103825408"/>
<aspace type="mprotect" size="103825408"/>
</malloc>
<!-- stream time 435.0 s: held 99.11 -> 100.44 MB, in use 69.14 -> 69.13 MB -->
<malloc version="1">
<heap nr="0">
<sizes>
  <size from="33" to="33" total="1584" count="48"/>
  <size from="49" to="49" total="441" count="9"/>
  <size from="65" to="65" total="1885" count="29"/>
  <size from="81" to="81" total="1863" count="23"/>
  <size from="97" to="97" total="1261" count="13"/>
  <size from="113" to="113" total="113" count="1"/>
  <size from="145" to="145" total="2030" count="14"/>
  <size from="161" to="161" total="644" count="4"/>
  <size from="177" to="177" total="354" count="2"/>
  <size from="193" to="193" total="579" count="3"/>
  <size from="209" to="209" total="627" count="3"/>
  <size from="225" to="225" total="225" count="1"/>
  <size from="241" to="241" total="964" count="4"/>
  <size from="257" to="257" total="514" count="2"/>
  <size from="273" to="273" total="273" count="1"/>
  <size from="321" to="321" total="321" count="1"/>
  <size from="353" to="353" total="353" count="1"/>
  <size from="369" to="369" total="369" count="1"/>
  <size from="401" to="401" total="401" count="1"/>
  <size from="433" to="433" total="433" count="1"/>
  <size from="465" to="465" total="465" count="1"/>
  <size from="481" to="481" total="481" count="1"/>
  <size from="497" to="497" total="497" count="1"/>
  <size from="513" to="513" total="513" count="1"/>
  <size from="529" to="529" total="1058" count="2"/>
  <size from="545" to="545" total="2180" count="4"/>
  <size from="561" to="561" total="561" count="1"/>
  <size from="609" to="609" total="609" count="1"/>
  <size from="625" to="625" total="1250" count="2"/>
  <size from="657" to="657" total="1314" count="2"/>
  <size from="673" to="673" total="673" count="1"/>
  <size from="689" to="689" total="1378" count="2"/>
  <size from="785" to="785" total="785" count="1"/>
  <size from="801" to="801" total="801" count="1"/>
  <size from="865" to="865" total="1730" count="2"/>
  <size from="913" to="913" total="913" count="1"/>
  <size from="961" to="961" total="961" count="1"/>
  <size from="977" to="977" total="977" count="1"/>
  <size from="1041" to="1073" total="2114" count="2"/>
  <size from="1169" to="1201" total="3555" count="3"/>
  <size from="1265" to="1265" total="1265" count="1"/>
  <size from="1361" to="1361" total="1361" count="1"/>
  <size from="1521" to="1521" total="1521" count="1"/>
  <size from="1809" to="1809" total="1809" count="1"/>
  <size from="2097" to="2097" total="2097" count="1"/>
  <size from="2321" to="2321" total="2321" count="1"/>
  <size from="2881" to="2881" total="2881" count="1"/>
  <size from="3105" to="3105" total="3105" count="1"/>
  <size from="4433" to="4433" total="4433" count="1"/>
  <size from="6769" to="6769" total="6769" count="1"/>
  <size from="7985" to="7985" total="7985" count="1"/>
  <size from="16609" to="17105" total="33714" count="2"/>
  <size from="26257" to="26257" total="26257" count="1"/>
  <size from="36401" to="36401" total="36401" count="1"/>
  <size from="40065" to="40065" total="40065" count="1"/>
  <size from="42577" to="59169" total="301366" count="6"/>
  <size from="68785" to="68785" total="68785" count="1"/>
  <size from="106129" to="112017" total="772807" count="7"/>
  <size from="186385" to="223665" total="410050" count="2"/>
  <size from="1192337" to="2115441" total="7017940" count="4"/>
  <unsorted from="289" to="289" total="289" count="1"/>
</sizes>
<total type="fast" count="0" size="0"/>
<total type="rest" count="231" size="14119350"/>
<system type="current" size="71217152"/>
<system type="max" size="71217152"/>
<aspace type="total" size="71217152"/>
<aspace type="mprotect" size="71217152"/>
</heap>
<heap nr="1">
<sizes>
  <size from="33" to="48" total="48" count="1"/>
  <size from="49" to="64" total="128" count="2"/>
  <size from="33" to="33" total="198" count="6"/>
  <size from="49" to="49" total="196" count="4"/>
  <size from="65" to="65" total="195" count="3"/>
  <size from="81" to="81" total="567" count="7"/>
  <size from="97" to="97" total="388" count="4"/>
  <size from="113" to="113" total="339" count="3"/>
  <size from="129" to="129" total="774" count="6"/>
  <size from="145" to="145" total="1160" count="8"/>
  <size from="193" to="193" total="1351" count="7"/>
  <size from="241" to="241" total="482" count="2"/>
  <size from="273" to="273" total="546" count="2"/>
  <size from="289" to="289" total="289" count="1"/>
  <size from="305" to="305" total="305" count="1"/>
  <size from="321" to="321" total="321" count="1"/>
  <size from="337" to="337" total="674" count="2"/>
  <size from="353" to="353" total="1412" count="4"/>
  <size from="513" to="513" total="1026" count="2"/>
  <size from="545" to="545" total="545" count="1"/>
  <size from="577" to="577" total="577" count="1"/>
  <size from="929" to="929" total="1858" count="2"/>
  <size from="1009" to="1009" total="1009" count="1"/>
  <size from="1057" to="1057" total="1057" count="1"/>
  <size from="1089" to="1089" total="1089" count="1"/>
  <size from="1281" to="1281" total="1281" count="1"/>
  <size from="1857" to="1857" total="1857" count="1"/>
  <size from="30065" to="30065" total="30065" count="1"/>
  <size from="111121" to="111473" total="222594" count="2"/>
  <size from="200017" to="200017" total="200017" count="1"/>
  <size from="344081" to="481121" total="6133822" count="14"/>
  <size from="524305" to="3320081" total="6813061" count="5"/>
</sizes>
<total type="fast" count="3" size="176"/>
<total type="rest" count="96" size="13422815"/>
<system type="current" size="25624576"/>
<system type="max" size="25624576"/>
<aspace type="total" size="25624576"/>
<aspace type="mprotect" size="25624576"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="2">
<sizes>
  <size from="33" to="48" total="48" count="1"/>
  <size from="33" to="33" total="132" count="4"/>
  <size from="49" to="49" total="147" count="3"/>
  <size from="65" to="65" total="195" count="3"/>
  <size from="81" to="81" total="324" count="4"/>
  <size from="97" to="97" total="194" count="2"/>
  <size from="113" to="113" total="226" count="2"/>
  <size from="129" to="129" total="774" count="6"/>
  <size from="145" to="145" total="1595" count="11"/>
  <size from="193" to="193" total="193" count="1"/>
  <size from="273" to="273" total="273" count="1"/>
  <size from="929" to="929" total="929" count="1"/>
  <size from="1009" to="1009" total="1009" count="1"/>
  <size from="1121" to="1121" total="1121" count="1"/>
  <size from="2433" to="2433" total="2433" count="1"/>
  <size from="2657" to="2657" total="2657" count="1"/>
  <size from="94289" to="94289" total="94289" count="1"/>
  <size from="442385" to="442385" total="1769540" count="4"/>
  <unsorted from="33" to="1880033" total="2317688" count="8"/>
</sizes>
<total type="fast" count="1" size="48"/>
<total type="rest" count="56" size="5245959"/>
<system type="current" size="8331264"/>
<system type="max" size="8331264"/>
<aspace type="total" size="8331264"/>
<aspace type="mprotect" size="8331264"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="3">
<sizes>
  <size from="33" to="48" total="96" count="2"/>
  <size from="49" to="64" total="128" count="2"/>
  <size from="65" to="80" total="160" count="2"/>
  <size from="97" to="112" total="560" count="5"/>
  <size from="113" to="128" total="8576" count="67"/>
  <size from="33" to="33" total="1419" count="43"/>
  <size from="49" to="49" total="588" count="12"/>
  <size from="65" to="65" total="845" count="13"/>
  <size from="81" to="81" total="891" count="11"/>
  <size from="97" to="97" total="582" count="6"/>
  <size from="161" to="161" total="161" count="1"/>
  <size from="385" to="385" total="1155" count="3"/>
  <size from="417" to="417" total="1251" count="3"/>
  <size from="465" to="465" total="930" count="2"/>
  <size from="481" to="481" total="962" count="2"/>
  <size from="513" to="513" total="513" count="1"/>
  <size from="625" to="625" total="1250" count="2"/>
  <size from="641" to="641" total="1923" count="3"/>
  <size from="737" to="737" total="737" count="1"/>
  <size from="785" to="785" total="785" count="1"/>
  <size from="929" to="929" total="929" count="1"/>
  <size from="1009" to="1009" total="1009" count="1"/>
  <size from="1105" to="1105" total="1105" count="1"/>
  <size from="1201" to="1201" total="1201" count="1"/>
  <size from="1393" to="1393" total="1393" count="1"/>
  <size from="1457" to="1457" total="1457" count="1"/>
  <size from="1473" to="1473" total="1473" count="1"/>
  <size from="2881" to="2881" total="2881" count="1"/>
  <unsorted from="209" to="321" total="530" count="2"/>
</sizes>
<total type="fast" count="78" size="9520"/>
<total type="rest" count="115" size="26930"/>
<system type="current" size="147456"/>
<system type="max" size="147456"/>
<aspace type="total" size="147456"/>
<aspace type="mprotect" size="147456"/>
<aspace type="subheaps" size="1"/>
</heap>
<total type="fast" count="82" size="9744"/>
<total type="rest" count="498" size="32815054"/>
<total type="mmap" count="0" size="0"/>
<system type="current" size="105320448"/>
<system type="max" size="105320448"/>
<aspace type="total" size="105320448"/>
<aspace type="mprotect" size="105320448"/>
</malloc>
