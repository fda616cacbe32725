<!-- stream time 2.0 s: held 84.14 -> 85.71 MB, in use 82.58 -> 83.52 MB -->
<malloc version="1">
<heap nr="0">
<sizes>
  <size from="33" to="33" total="1947" count="59"/>
  <size from="49" to="49" total="588" count="12"/>
  <size from="65" to="65" total="2925" count="45"/>
  <size from="81" to="81" total="972" count="12"/>
  <size from="97" to="97" total="776" count="8"/>
  <size from="177" to="177" total="354" count="2"/>
  <size from="193" to="193" total="1544" count="8"/>
  <size from="209" to="209" total="627" count="3"/>
  <size from="241" to="241" total="241" count="1"/>
  <size from="273" to="273" total="546" count="2"/>
  <size from="321" to="321" total="321" count="1"/>
  <size from="561" to="561" total="561" count="1"/>
  <size from="657" to="657" total="1314" count="2"/>
  <size from="769" to="769" total="769" count="1"/>
  <size from="881" to="881" total="881" count="1"/>
  <size from="1041" to="1041" total="1041" count="1"/>
  <size from="10353" to="10353" total="10353" count="1"/>
  <size from="36849" to="36849" total="36849" count="1"/>
  <size from="44129" to="44129" total="44129" count="1"/>
  <size from="693473" to="693473" total="693473" count="1"/>
  <unsorted from="1537" to="1537" total="1537" count="1"/>
</sizes>
<total type="fast" count="0" size="0"/>
<total type="rest" count="165" size="934788"/>
<system type="current" size="64393216"/>
<system type="max" size="64393216"/>
<aspace type="total" size="64393216"/>
<aspace type="mprotect" size="64393216"/>
</heap>
<heap nr="1">
<sizes>
  <size from="33" to="48" total="288" count="6"/>
  <size from="49" to="64" total="64" count="1"/>
  <size from="65" to="80" total="80" count="1"/>
  <size from="113" to="128" total="128" count="1"/>
  <size from="49" to="49" total="98" count="2"/>
  <size from="81" to="81" total="162" count="2"/>
  <size from="97" to="97" total="388" count="4"/>
  <size from="113" to="113" total="113" count="1"/>
  <size from="129" to="129" total="129" count="1"/>
  <size from="145" to="145" total="580" count="4"/>
  <size from="3121" to="3121" total="6242" count="2"/>
  <size from="149137" to="149137" total="149137" count="1"/>
  <unsorted from="2497" to="2497" total="2497" count="1"/>
</sizes>
<total type="fast" count="9" size="560"/>
<total type="rest" count="19" size="366002"/>
<system type="current" size="5922816"/>
<system type="max" size="5922816"/>
<aspace type="total" size="5922816"/>
<aspace type="mprotect" size="5922816"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="2">
<sizes>
  <size from="33" to="33" total="33" count="1"/>
  <size from="49" to="49" total="343" count="7"/>
  <size from="65" to="65" total="65" count="1"/>
  <size from="97" to="97" total="97" count="1"/>
  <size from="129" to="129" total="258" count="2"/>
  <size from="273" to="273" total="273" count="1"/>
  <size from="337" to="337" total="337" count="1"/>
  <size from="1041" to="1041" total="1041" count="1"/>
  <size from="1841" to="1841" total="1841" count="1"/>
  <size from="2081" to="2081" total="2081" count="1"/>
  <size from="4161" to="4161" total="8322" count="2"/>
  <size from="6849" to="6849" total="6849" count="1"/>
  <size from="98273" to="98273" total="98273" count="1"/>
  <size from="98769" to="114689" total="213458" count="2"/>
  <unsorted from="573521" to="573521" total="573521" count="1"/>
</sizes>
<total type="fast" count="0" size="0"/>
<total type="rest" count="25" size="909560"/>
<system type="current" size="19419136"/>
<system type="max" size="19419136"/>
<aspace type="total" size="19419136"/>
<aspace type="mprotect" size="19419136"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="3">
<sizes>
  <size from="33" to="48" total="192" count="4"/>
  <size from="49" to="64" total="128" count="2"/>
  <size from="97" to="112" total="112" count="1"/>
  <size from="49" to="49" total="98" count="2"/>
  <size from="65" to="65" total="195" count="3"/>
  <size from="1281" to="1281" total="1281" count="1"/>
  <unsorted from="513" to="513" total="513" count="1"/>
</sizes>
<total type="fast" count="7" size="432"/>
<total type="rest" count="8" size="78791"/>
<system type="current" size="135168"/>
<system type="max" size="135168"/>
<aspace type="total" size="135168"/>
<aspace type="mprotect" size="135168"/>
<aspace type="subheaps" size="1"/>
</heap>
<total type="fast" count="16" size="992"/>
<total type="rest" count="217" size="2289141"/>
<total type="mmap" count="0" size="0"/>
<system type="current" size="89870336"/>
<system type="max" size="89870336"/>
<aspace type="total" size="89870336"/>
<aspace type="mprotect" size="89870336"/>
</malloc>
<!-- stream time 5.0 s: held 85.90 -> 89.56 MB, in use 83.54 -> 85.39 MB -->
<malloc version="1">
<heap nr="0">
<sizes>
  <size from="33" to="33" total="1617" count="49"/>
  <size from="49" to="49" total="392" count="8"/>
  <size from="65" to="65" total="3055" count="47"/>
  <size from="81" to="81" total="1215" count="15"/>
  <size from="97" to="97" total="776" count="8"/>
  <size from="145" to="145" total="145" count="1"/>
  <size from="193" to="193" total="965" count="5"/>
  <size from="209" to="209" total="627" count="3"/>
  <size from="241" to="241" total="482" count="2"/>
  <size from="273" to="273" total="819" count="3"/>
  <size from="321" to="321" total="321" count="1"/>
  <size from="353" to="353" total="353" count="1"/>
  <size from="545" to="545" total="545" count="1"/>
  <size from="561" to="561" total="561" count="1"/>
  <size from="657" to="657" total="1971" count="3"/>
  <size from="769" to="769" total="769" count="1"/>
  <size from="881" to="881" total="881" count="1"/>
  <size from="1041" to="1041" total="1041" count="1"/>
  <size from="10353" to="10353" total="10353" count="1"/>
  <size from="36401" to="36401" total="36401" count="1"/>
  <size from="44129" to="44129" total="44129" count="1"/>
  <size from="693473" to="1920017" total="2613490" count="2"/>
  <unsorted from="1537" to="1537" total="1537" count="1"/>
</sizes>
<total type="fast" count="0" size="0"/>
<total type="rest" count="158" size="2857405"/>
<system type="current" size="68235264"/>
<system type="max" size="68235264"/>
<aspace type="total" size="68235264"/>
<aspace type="mprotect" size="68235264"/>
</heap>
<heap nr="1">
<sizes>
  <size from="17" to="32" total="32" count="1"/>
  <size from="33" to="48" total="144" count="3"/>
  <size from="49" to="64" total="128" count="2"/>
  <size from="113" to="128" total="128" count="1"/>
  <size from="49" to="49" total="98" count="2"/>
  <size from="65" to="65" total="130" count="2"/>
  <size from="81" to="81" total="729" count="9"/>
  <size from="97" to="97" total="776" count="8"/>
  <size from="113" to="113" total="339" count="3"/>
  <size from="129" to="129" total="645" count="5"/>
  <size from="145" to="145" total="1450" count="10"/>
  <size from="161" to="161" total="483" count="3"/>
  <size from="177" to="177" total="1947" count="11"/>
  <size from="305" to="305" total="305" count="1"/>
  <size from="657" to="657" total="657" count="1"/>
  <size from="1041" to="1041" total="2082" count="2"/>
  <size from="1105" to="1121" total="2226" count="2"/>
  <size from="1201" to="1201" total="1201" count="1"/>
  <size from="1281" to="1281" total="2562" count="2"/>
  <size from="2065" to="2065" total="2065" count="1"/>
  <size from="3633" to="3633" total="3633" count="1"/>
  <size from="4369" to="4369" total="4369" count="1"/>
  <size from="116849" to="116849" total="116849" count="1"/>
  <unsorted from="81" to="81" total="81" count="1"/>
</sizes>
<total type="fast" count="7" size="432"/>
<total type="rest" count="68" size="549987"/>
<system type="current" size="6123520"/>
<system type="max" size="6123520"/>
<aspace type="total" size="6123520"/>
<aspace type="mprotect" size="6123520"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="2">
<sizes>
  <size from="33" to="33" total="66" count="2"/>
  <size from="49" to="49" total="147" count="3"/>
  <size from="65" to="65" total="65" count="1"/>
  <size from="81" to="81" total="405" count="5"/>
  <size from="113" to="113" total="226" count="2"/>
  <size from="129" to="129" total="903" count="7"/>
  <size from="145" to="145" total="870" count="6"/>
  <size from="161" to="161" total="161" count="1"/>
  <size from="177" to="177" total="531" count="3"/>
  <size from="305" to="305" total="305" count="1"/>
  <size from="529" to="529" total="529" count="1"/>
  <size from="3649" to="3649" total="3649" count="1"/>
  <size from="98273" to="98273" total="98273" count="1"/>
  <size from="98769" to="114689" total="213458" count="2"/>
  <unsorted from="458817" to="458817" total="458817" count="1"/>
</sizes>
<total type="fast" count="0" size="0"/>
<total type="rest" count="38" size="895877"/>
<system type="current" size="19419136"/>
<system type="max" size="19419136"/>
<aspace type="total" size="19419136"/>
<aspace type="mprotect" size="19419136"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="3">
<sizes>
  <size from="33" to="48" total="48" count="1"/>
  <size from="49" to="64" total="128" count="2"/>
  <size from="97" to="112" total="560" count="5"/>
  <size from="49" to="49" total="392" count="8"/>
  <size from="65" to="65" total="650" count="10"/>
  <size from="97" to="97" total="97" count="1"/>
  <size from="129" to="129" total="645" count="5"/>
  <unsorted from="321" to="321" total="321" count="1"/>
</sizes>
<total type="fast" count="8" size="736"/>
<total type="rest" count="26" size="62137"/>
<system type="current" size="135168"/>
<system type="max" size="135168"/>
<aspace type="total" size="135168"/>
<aspace type="mprotect" size="135168"/>
<aspace type="subheaps" size="1"/>
</heap>
<total type="fast" count="15" size="1168"/>
<total type="rest" count="290" size="4365406"/>
<total type="mmap" count="0" size="0"/>
<system type="current" size="93913088"/>
<system type="max" size="93913088"/>
<aspace type="total" size="93913088"/>
<aspace type="mprotect" size="93913088"/>
</malloc>
<!-- stream time 9.0 s: held 90.10 -> 91.05 MB, in use 85.79 -> 86.55 MB -->
<malloc version="1">
<heap nr="0">
<sizes>
  <size from="33" to="33" total="1617" count="49"/>
  <size from="49" to="49" total="294" count="6"/>
  <size from="65" to="65" total="3055" count="47"/>
  <size from="81" to="81" total="1215" count="15"/>
  <size from="113" to="113" total="113" count="1"/>
  <size from="145" to="145" total="145" count="1"/>
  <size from="177" to="177" total="177" count="1"/>
  <size from="193" to="193" total="965" count="5"/>
  <size from="209" to="209" total="627" count="3"/>
  <size from="241" to="241" total="482" count="2"/>
  <size from="321" to="321" total="321" count="1"/>
  <size from="353" to="353" total="353" count="1"/>
  <size from="545" to="545" total="545" count="1"/>
  <size from="561" to="561" total="561" count="1"/>
  <size from="657" to="657" total="1971" count="3"/>
  <size from="769" to="769" total="769" count="1"/>
  <size from="881" to="881" total="881" count="1"/>
  <size from="1041" to="1041" total="1041" count="1"/>
  <size from="10353" to="10353" total="10353" count="1"/>
  <size from="36401" to="36401" total="36401" count="1"/>
  <size from="44129" to="44129" total="44129" count="1"/>
  <size from="693473" to="1920017" total="2613490" count="2"/>
  <unsorted from="1537" to="1537" total="1537" count="1"/>
</sizes>
<total type="fast" count="0" size="0"/>
<total type="rest" count="147" size="2856002"/>
<system type="current" size="68235264"/>
<system type="max" size="68235264"/>
<aspace type="total" size="68235264"/>
<aspace type="mprotect" size="68235264"/>
</heap>
<heap nr="1">
<sizes>
  <size from="17" to="32" total="128" count="4"/>
  <size from="33" to="48" total="240" count="5"/>
  <size from="49" to="64" total="64" count="1"/>
  <size from="65" to="80" total="80" count="1"/>
  <size from="113" to="128" total="128" count="1"/>
  <size from="33" to="33" total="33" count="1"/>
  <size from="81" to="81" total="162" count="2"/>
  <size from="97" to="97" total="485" count="5"/>
  <size from="113" to="113" total="226" count="2"/>
  <size from="129" to="129" total="129" count="1"/>
  <size from="145" to="145" total="870" count="6"/>
  <size from="161" to="161" total="161" count="1"/>
  <size from="273" to="273" total="546" count="2"/>
  <size from="305" to="305" total="305" count="1"/>
  <size from="337" to="337" total="337" count="1"/>
  <size from="369" to="369" total="738" count="2"/>
  <size from="385" to="385" total="385" count="1"/>
  <size from="401" to="401" total="401" count="1"/>
  <size from="433" to="433" total="433" count="1"/>
  <size from="465" to="465" total="465" count="1"/>
  <size from="497" to="497" total="994" count="2"/>
  <size from="545" to="545" total="545" count="1"/>
  <size from="577" to="577" total="1731" count="3"/>
  <size from="689" to="689" total="689" count="1"/>
  <size from="753" to="753" total="753" count="1"/>
  <size from="817" to="817" total="817" count="1"/>
  <size from="1041" to="1041" total="1041" count="1"/>
  <size from="1105" to="1105" total="1105" count="1"/>
  <size from="6753" to="6753" total="6753" count="1"/>
  <size from="17905" to="19569" total="37474" count="2"/>
  <size from="51537" to="51537" total="51537" count="1"/>
  <size from="131105" to="131105" total="131105" count="1"/>
  <size from="393249" to="393249" total="393249" count="1"/>
  <unsorted from="33" to="33" total="33" count="1"/>
</sizes>
<total type="fast" count="12" size="640"/>
<total type="rest" count="47" size="975310"/>
<system type="current" size="6582272"/>
<system type="max" size="6582272"/>
<aspace type="total" size="6582272"/>
<aspace type="mprotect" size="6582272"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="2">
<sizes>
  <size from="33" to="33" total="99" count="3"/>
  <size from="49" to="49" total="294" count="6"/>
  <size from="65" to="65" total="260" count="4"/>
  <size from="81" to="81" total="162" count="2"/>
  <size from="97" to="97" total="194" count="2"/>
  <size from="113" to="113" total="113" count="1"/>
  <size from="129" to="129" total="903" count="7"/>
  <size from="145" to="145" total="290" count="2"/>
  <size from="1105" to="1105" total="1105" count="1"/>
  <size from="1281" to="1281" total="2562" count="2"/>
  <size from="1345" to="1345" total="1345" count="1"/>
  <size from="1745" to="1745" total="1745" count="1"/>
  <size from="3201" to="3201" total="3201" count="1"/>
  <size from="3649" to="3649" total="3649" count="1"/>
  <size from="15393" to="16369" total="31762" count="2"/>
  <size from="16481" to="16481" total="16481" count="1"/>
  <size from="55825" to="57377" total="113202" count="2"/>
  <size from="76785" to="76785" total="76785" count="1"/>
  <size from="98353" to="98353" total="98353" count="1"/>
  <unsorted from="229409" to="232657" total="462066" count="2"/>
</sizes>
<total type="fast" count="0" size="0"/>
<total type="rest" count="44" size="817227"/>
<system type="current" size="20516864"/>
<system type="max" size="20516864"/>
<aspace type="total" size="20516864"/>
<aspace type="mprotect" size="20516864"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="3">
<sizes>
  <size from="33" to="48" total="48" count="1"/>
  <size from="49" to="64" total="128" count="2"/>
  <size from="97" to="112" total="448" count="4"/>
  <size from="113" to="128" total="512" count="4"/>
  <size from="33" to="33" total="33" count="1"/>
  <size from="49" to="49" total="343" count="7"/>
  <size from="65" to="65" total="845" count="13"/>
  <size from="81" to="81" total="81" count="1"/>
  <size from="97" to="97" total="97" count="1"/>
  <size from="193" to="193" total="193" count="1"/>
  <size from="1089" to="1089" total="2178" count="2"/>
  <unsorted from="321" to="849" total="1170" count="2"/>
</sizes>
<total type="fast" count="11" size="1136"/>
<total type="rest" count="29" size="64972"/>
<system type="current" size="135168"/>
<system type="max" size="135168"/>
<aspace type="total" size="135168"/>
<aspace type="mprotect" size="135168"/>
<aspace type="subheaps" size="1"/>
</heap>
<total type="fast" count="23" size="1776"/>
<total type="rest" count="267" size="4713511"/>
<total type="mmap" count="0" size="0"/>
<system type="current" size="95469568"/>
<system type="max" size="95469568"/>
<aspace type="total" size="95469568"/>
<aspace type="mprotect" size="95469568"/>
</malloc>
<!-- stream time 11.0 s: held 91.05 -> 91.72 MB, in use 86.55 -> 87.32 MB -->
<malloc version="1">
<heap nr="0">
<sizes>
  <size from="33" to="33" total="1683" count="51"/>
  <size from="49" to="49" total="833" count="17"/>
  <size from="65" to="65" total="3250" count="50"/>
  <size from="81" to="81" total="1053" count="13"/>
  <size from="97" to="97" total="291" count="3"/>
  <size from="113" to="113" total="678" count="6"/>
  <size from="129" to="129" total="387" count="3"/>
  <size from="145" to="145" total="145" count="1"/>
  <size from="177" to="177" total="177" count="1"/>
  <size from="289" to="289" total="289" count="1"/>
  <size from="417" to="417" total="417" count="1"/>
  <size from="44129" to="44129" total="44129" count="1"/>
  <size from="693473" to="1920017" total="2613490" count="2"/>
  <unsorted from="31889" to="31889" total="31889" count="1"/>
</sizes>
<total type="fast" count="0" size="0"/>
<total type="rest" count="152" size="2833671"/>
<system type="current" size="68235264"/>
<system type="max" size="68235264"/>
<aspace type="total" size="68235264"/>
<aspace type="mprotect" size="68235264"/>
</heap>
<heap nr="1">
<sizes>
  <size from="17" to="32" total="32" count="1"/>
  <size from="33" to="48" total="288" count="6"/>
  <size from="49" to="64" total="64" count="1"/>
  <size from="65" to="80" total="80" count="1"/>
  <size from="113" to="128" total="128" count="1"/>
  <size from="33" to="33" total="429" count="13"/>
  <size from="49" to="49" total="49" count="1"/>
  <size from="65" to="65" total="65" count="1"/>
  <size from="81" to="81" total="405" count="5"/>
  <size from="97" to="97" total="582" count="6"/>
  <size from="113" to="113" total="678" count="6"/>
  <size from="129" to="129" total="645" count="5"/>
  <size from="145" to="145" total="725" count="5"/>
  <size from="1121" to="1121" total="2242" count="2"/>
  <size from="1489" to="1489" total="1489" count="1"/>
  <size from="1601" to="1601" total="1601" count="1"/>
  <size from="1969" to="1969" total="1969" count="1"/>
  <size from="2241" to="2241" total="2241" count="1"/>
  <size from="2705" to="2705" total="2705" count="1"/>
  <size from="2801" to="2801" total="2801" count="1"/>
  <size from="3201" to="3201" total="3201" count="1"/>
  <size from="6177" to="6177" total="6177" count="1"/>
  <size from="17905" to="19601" total="37506" count="2"/>
  <size from="51313" to="51313" total="51313" count="1"/>
  <size from="131089" to="131105" total="393283" count="3"/>
  <size from="393249" to="393249" total="393249" count="1"/>
  <unsorted from="33" to="33" total="33" count="1"/>
</sizes>
<total type="fast" count="10" size="592"/>
<total type="rest" count="61" size="905196"/>
<system type="current" size="7290880"/>
<system type="max" size="7290880"/>
<aspace type="total" size="7290880"/>
<aspace type="mprotect" size="7290880"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="2">
<sizes>
  <size from="33" to="33" total="231" count="7"/>
  <size from="49" to="49" total="147" count="3"/>
  <size from="65" to="65" total="130" count="2"/>
  <size from="81" to="81" total="81" count="1"/>
  <size from="97" to="97" total="582" count="6"/>
  <size from="113" to="113" total="226" count="2"/>
  <size from="129" to="129" total="258" count="2"/>
  <size from="145" to="145" total="435" count="3"/>
  <size from="161" to="161" total="322" count="2"/>
  <size from="177" to="177" total="177" count="1"/>
  <size from="193" to="193" total="579" count="3"/>
  <size from="241" to="241" total="241" count="1"/>
  <size from="305" to="305" total="305" count="1"/>
  <size from="321" to="321" total="321" count="1"/>
  <size from="465" to="465" total="930" count="2"/>
  <size from="545" to="545" total="545" count="1"/>
  <size from="801" to="801" total="801" count="1"/>
  <size from="12337" to="16369" total="28706" count="2"/>
  <size from="55329" to="57377" total="112706" count="2"/>
  <size from="75841" to="75841" total="75841" count="1"/>
  <size from="98353" to="98353" total="98353" count="1"/>
  <unsorted from="229409" to="245889" total="475298" count="2"/>
</sizes>
<total type="fast" count="0" size="0"/>
<total type="rest" count="48" size="799871"/>
<system type="current" size="20516864"/>
<system type="max" size="20516864"/>
<aspace type="total" size="20516864"/>
<aspace type="mprotect" size="20516864"/>
<aspace type="subheaps" size="1"/>
</heap>
<heap nr="3">
<sizes>
  <size from="33" to="48" total="48" count="1"/>
  <size from="49" to="64" total="128" count="2"/>
  <size from="97" to="112" total="10864" count="97"/>
  <size from="33" to="33" total="231" count="7"/>
  <size from="49" to="49" total="637" count="13"/>
  <size from="65" to="65" total="910" count="14"/>
  <size from="97" to="97" total="291" count="3"/>
  <size from="113" to="113" total="113" count="1"/>
  <size from="129" to="129" total="129" count="1"/>
  <unsorted from="321" to="321" total="321" count="1"/>
</sizes>
<total type="fast" count="100" size="11040"/>
<total type="rest" count="41" size="60792"/>
<system type="current" size="135168"/>
<system type="max" size="135168"/>
<aspace type="total" size="135168"/>
<aspace type="mprotect" size="135168"/>
<aspace type="subheaps" size="1"/>
</heap>
<total type="fast" count="110" size="11632"/>
<total type="rest" count="302" size="4599530"/>
<total type="mmap" count="0" size="0"/>
<system type="current" size="96178176"/>
<system type="max" size="96178176"/>
<aspace type="total" size="96178176"/>
<aspace type="mprotect" size="96178176"/>
</malloc>
